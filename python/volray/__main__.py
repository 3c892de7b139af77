"""python -m volray ...: the volray command line (the program installed with the module)."""
import os
import sys

from . import cli_path

if __name__ == "__main__":
    program = cli_path()
    os.execv(program, [program] + sys.argv[1:])
