"""Host functions of relations, `{module.func}`: looked up as `module.py` beside the spec file,
then on the Python path. Shared by the compiler (to check) and generated models (to call)."""

from __future__ import annotations

import difflib
import importlib
import importlib.util
import os
import sys
from importlib.machinery import PathFinder

from .cache import file_digest


class HostError(Exception):
    pass


_loaded: dict[tuple[str, str], object] = {}


def load_module(module: str, directory: str):
    key = (module, directory)
    if key in _loaded:
        return _loaded[key]
    beside = os.path.join(directory, *module.split(".")) + ".py"
    try:
        if os.path.isfile(beside):
            spec = importlib.util.spec_from_file_location(f"polesynth_host_{module}", beside)
            loaded = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(loaded)
        else:
            loaded = importlib.import_module(module)
    except ModuleNotFoundError as exc:
        if exc.name and module.startswith(exc.name):
            raise HostError(
                f"host module `{module}` not found: there is no `{module.replace('.', '/')}.py` "
                "beside the spec, and no such module on the Python path"
            ) from None
        raise HostError(f"host module `{module}` cannot be imported: {exc}") from None
    except Exception as exc:  # the user's module failed while importing
        raise HostError(f"host module `{module}` failed to import: {type(exc).__name__}: {exc}") \
            from None
    _loaded[key] = loaded
    return loaded


def find_module(module: str, directory: str) -> None:
    """Check that a host module exists, without running any of its code (as `check` and `plan`
    must not): HostError if it does not."""
    if os.path.isfile(os.path.join(directory, *module.split(".")) + ".py"):
        return
    search = None
    for depth, part in enumerate(module.split(".")):
        name = ".".join(module.split(".")[: depth + 1])
        found = sys.modules.get(name)
        spec = found.__spec__ if found is not None else PathFinder.find_spec(name, search)
        if spec is None and name in sys.builtin_module_names:
            return
        if spec is None:
            raise HostError(
                f"host module `{module}` not found: there is no `{module.replace('.', '/')}.py` "
                "beside the spec, and no such module on the Python path"
            )
        search = spec.submodule_search_locations


def load_function(module: str, func: str, directory: str):
    loaded = load_module(module, directory)
    fn = getattr(loaded, func, None)
    if not callable(fn):
        names = [n for n in dir(loaded) if not n.startswith("_") and callable(getattr(loaded, n))]
        close = difflib.get_close_matches(func, names, n=1)
        hint = f"; did you mean `{close[0]}`?" if close else ""
        raise HostError(f"host module `{module}` has no function `{func}`{hint}")
    return fn


def module_digest(module: str, directory: str) -> str:
    """A digest of a loaded host module's source (its name where it has no source file, as a
    built-in module): a study whose host module changed is another study."""
    path = getattr(load_module(module, directory), "__file__", None)
    return (file_digest(path) if path else None) or module
