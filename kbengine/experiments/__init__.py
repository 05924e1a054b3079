"""The experiment harnesses (``sandy experiment NAME``): each writes CSV, PNG and a JSON summary."""

__all__ = ["grounding", "layout"]
