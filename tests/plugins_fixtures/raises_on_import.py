"""Its import fails: the module itself raises."""

raise RuntimeError("fixture plugin crashes at import")
