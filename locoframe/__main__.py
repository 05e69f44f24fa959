"""python -m locoframe"""

from locoframe.cli import main

main()
