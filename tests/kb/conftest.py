"""Shared fixtures of the knowledge-base tests."""

from __future__ import annotations

import pytest

from kbengine.kb import KnowledgeBase


@pytest.fixture
def kb():
    """A fresh, empty knowledge base (the basic concept hierarchy only)."""
    base = KnowledgeBase()
    yield base
    base.close()


@pytest.fixture
def mall(kb):
    """The mall example of thesis 4.1.1 (Person, Shop, Corridor, Advertisement)."""
    kb.add_class("shop", "location")
    kb.add_class("corridor", "location")
    kb.add_class("advertisement", "abstract_thing")
    kb.add_class("shop_door", "door")
    kb.declare_relation("has_advertisement", "shop", "advertisement")
    kb.add_instance("shop_1", "shop")
    kb.add_instance("corridor_1", "corridor")
    kb.add_instance("door_1", "shop_door")
    kb.add_instance("ad_1", "advertisement")
    kb.add_instance("alice", "person")
    kb.tell("connects", "door_1", "shop_1")
    kb.tell("connects", "door_1", "corridor_1")
    kb.tell("has_advertisement", "shop_1", "ad_1")
    return kb
