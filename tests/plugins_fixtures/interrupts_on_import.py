"""Its import raises KeyboardInterrupt, with no Ctrl-C pressed."""

raise KeyboardInterrupt
