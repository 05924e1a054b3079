"""kbengine: the hub of Sandy -- knowledge, language, the agent and its interfaces.

Only :mod:`kbengine.kb` talks to SWI-Prolog (through pyswip); everything else goes
through :class:`kbengine.kb.KnowledgeBase`.
"""

__version__ = "0.1.0"
