"""A griffe extension for the Python API reference (mkdocs.yml loads it).

The signatures come from the package's sources read statically
(python/aeroplate/__init__.py and the type stubs _aeroplate.pyi); the
compiled module's docstrings (the Rust `///` comments that pyo3 turns into
`__doc__`) are not in the stubs, so they are read from the installed
package and set on the stubs' objects here. A public name that has no
docstring in either is logged as a warning, which `mkdocs build --strict`
turns into an error: every Python name is documented in the reference.
"""

from __future__ import annotations

import importlib
import inspect
import logging
import re
from typing import Any

import griffe

LOG = logging.getLogger("mkdocs.plugins.aeroplate")


def _runtime(path: str) -> Any:
    """The live object for a dotted griffe path such as aeroplate._aeroplate.Model.sweep."""
    parts = path.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj: Any = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        for name in parts[i:]:
            obj = inspect.getattr_static(obj, name)
        return obj
    raise ImportError(path)


def _markdown(doc: str) -> str:
    """reST roles (:class:`X`) as code; the rest of the docstrings is Markdown-compatible."""
    return re.sub(r":(?:class|func|meth|attr|mod|exc):`~?([^`]+)`", r"`\1`", doc)


class RuntimeDocstrings(griffe.Extension):
    """Fill the stubs' missing docstrings from the installed compiled module."""

    def on_package(self, *, pkg: griffe.Module, **kwargs: Any) -> None:
        if pkg.name != "aeroplate":
            return
        self._visit(pkg)
        self._roles(pkg)

    def _roles(self, obj: griffe.Object) -> None:
        """Every docstring's reST roles as Markdown code."""
        if obj.docstring:
            obj.docstring.value = _markdown(obj.docstring.value)
        for member in obj.members.values():
            if not member.is_alias:
                self._roles(member)

    def _visit(self, obj: griffe.Object) -> None:
        for member in list(obj.members.values()):
            if member.is_alias or (member.name.startswith("_") and member.name != "__version__"):
                continue
            self._fill(member)
            if member.is_class:
                self._visit(member)
        if obj.is_module and obj.name == "aeroplate":
            self._visit(obj["_aeroplate"])

    def _fill(self, member: griffe.Object) -> None:
        try:
            live = _runtime(member.path)
        except AttributeError:
            # An instance attribute (ConfigError.key, set when raised): the stub's docstring.
            if not member.is_attribute:
                LOG.warning("aeroplate: %s is in the stubs but not in the installed package", member.path)
            elif not member.docstring:
                LOG.warning("aeroplate: %s has no docstring", member.path)
            return
        except ImportError as e:
            LOG.warning("aeroplate: cannot import the installed package for %s (%s)", member.path, e)
            return
        doc = getattr(live, "__doc__", None)
        if isinstance(live, (classmethod, staticmethod)):
            doc = live.__func__.__doc__
        # A pyo3 class's runtime doc is its Rust doc comment: the fuller one.
        if doc and (not member.docstring or len(doc) > len(member.docstring.value)):
            if not (member.is_attribute and type(live).__name__ in {"str", "int", "float", "list", "tuple"}):
                member.docstring = griffe.Docstring(_markdown(inspect.cleandoc(doc)), parent=member)
        if not member.docstring or not member.docstring.value.strip():
            LOG.warning("aeroplate: %s has no docstring", member.path)
