"""What each choice of a registry is, for help texts and descriptors: its `summary`, else the
first paragraph of its docstring, so a new model says what it is where it is written."""

from __future__ import annotations

from collections.abc import Mapping


def choice_summaries(registry: Mapping[str, object]) -> str:
    """The choices with what each is: "point: one radial spring...; enveloping: ..."."""

    def summary(choice: object) -> str:
        text = getattr(choice, "summary", None) or (choice.__doc__ or "").strip().split("\n\n")[0]
        text = " ".join(text.split()).rstrip(".")
        return text[:1].lower() + text[1:]

    return "; ".join(f"{name}: {summary(choice)}" for name, choice in registry.items())
