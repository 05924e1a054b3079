"""RDF export and import of a knowledge base (Turtle, RDF/XML) -- thesis 4.1, 4.3.

The semantic map's knowledge leaves Sandy as OWL-flavoured RDF written by SWI-Prolog's
semweb library (prolog/rdf.pl gives the mapping), so that Protégé or rdflib read it, and
comes back through :func:`import_rdf` as one checked transaction.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from kbengine.errors import KBConsistencyError, KBInputError
from kbengine.kb.terms import Term, change_of

if TYPE_CHECKING:
    from kbengine.kb.engine import KnowledgeBase, TransactionResult

__all__ = ["FORMATS", "export_rdf", "format_of", "import_rdf"]

#: The formats and their usual file extensions.
FORMATS = {"turtle": (".ttl",), "rdfxml": (".rdf", ".owl", ".xml")}


def format_of(path: Path, format: str | None = None) -> str:
    """The RDF format named, or guessed from the file extension (turtle by default)."""
    if format is not None:
        if format not in FORMATS:
            raise KBInputError(f"unknown RDF format {format!r} (expected turtle or rdfxml)")
        return format
    for name, exts in FORMATS.items():
        if path.suffix.lower() in exts:
            return name
    return "turtle"


def export_rdf(kb: KnowledgeBase, path: Path | str, format: str = "turtle") -> None:
    """Write ``kb``'s classes, relations, instances and facts to ``path`` as ``format`` (``turtle`` or ``rdfxml``)."""
    path = Path(path)
    fmt = format_of(path, format)
    result = kb._call("kb_export_rdf", str(Path(path)), fmt)
    if isinstance(result, Term) and result.name == "error":
        raise KBInputError(f"{path}: cannot write RDF: {result.args[1]}")


def import_rdf(kb: KnowledgeBase, path: Path | str, format: str | None = None) -> TransactionResult:
    """Read ``path`` (Turtle or RDF/XML) into ``kb`` in one checked transaction.

    Raises :class:`KBInputError` when the file is missing or unreadable and
    :class:`KBConsistencyError` when its facts contradict each other or the KB.
    """
    path = Path(path)
    if not path.is_file():
        raise KBInputError(f"{path}: no such file")
    result = kb._call("kb_import_rdf", str(path), format_of(path, format))
    if result.name == "error":
        raise KBInputError(f"{path}: cannot read RDF: {result.args[1]}")
    changes = [change_of(t) for t in result.args[0]]
    try:
        outcome = kb.apply(changes)
    except KBInputError:
        raise
    except Exception as exc:  # a fact the KB cannot store (bad names)
        raise KBInputError(f"{path}: {exc}") from None
    if not outcome.committed:
        raise KBConsistencyError(list(outcome.violations))
    return outcome
