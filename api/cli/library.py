"""`polesynth lib`: the library path in search order and the packages found on it, in the
format the language's reference gives (`library path:`, one directory a line, the standard
library last; `packages:`, one `NAME  FILE` line a package)."""

from __future__ import annotations

from ..compiler.front import library


def lib(args) -> int:
    directories = library.search_path(args.lib)
    print("library path:")
    for directory in directories:
        print(directory)
    print("packages:")
    for name, file in library.packages(directories):
        print(f"{name}  {file}")
    return 0
