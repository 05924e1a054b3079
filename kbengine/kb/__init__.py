"""The KB bridge: the only place that talks to SWI-Prolog (pyswip) -- thesis 4.1.

:class:`KnowledgeBase` (engine), safe terms (:mod:`~kbengine.kb.terms`), checked
transactions, the journal (:mod:`~kbengine.kb.journal`) and RDF I/O (:mod:`~kbengine.kb.rdf`).
"""

from kbengine.kb.engine import KnowledgeBase, Transaction, TransactionResult, Violation
from kbengine.kb.journal import Journal
from kbengine.kb.rdf import export_rdf, import_rdf
from kbengine.kb.terms import Change, Term, Text, Var, quote

__all__ = [
    "Change", "Journal", "KnowledgeBase", "Term", "Text", "Transaction", "TransactionResult",
    "Var", "Violation", "export_rdf", "import_rdf", "quote",
]
