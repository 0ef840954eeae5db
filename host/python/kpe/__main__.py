"""`python -m kpe ARGS` and the console script `kpe` that `pip install`
makes: run the kpe command installed inside the package (kpe/bin/kpe, put
there by setup.py) with ARGS. A CMake build has the command at build/kpe and
`cmake --install` at PREFIX/bin/kpe instead."""
import os
import sys
from pathlib import Path


def main():
    command = Path(__file__).resolve().parent / "bin" / "kpe"
    if not os.access(command, os.X_OK):
        sys.exit(f"kpe: {command} does not exist: the command is installed beside the module by "
                 "`pip install`; run build/kpe or PREFIX/bin/kpe of a CMake build instead")
    # argv[0] "kpe": the command names itself so in its usage lines.
    os.execv(command, ["kpe", *sys.argv[1:]])


if __name__ == "__main__":
    main()
