"""Reading a deck: TOML (`tomllib`) → the pydantic model of its `kind` → a validated deck,
or one `DeckError` line; the JSON Schema of every kind (`deck_schema`)."""

from __future__ import annotations

import difflib
import os
import tomllib
from pathlib import Path
from typing import Annotated, Union

from pydantic import Field, TypeAdapter, ValidationError

from ._errors import DeckError, deck_error
from ._keys import DeckTable
from ._single import SingleDeck
from ._studies import CWCDeck, PaperDeck, RiskDeck, SensitivityDeck

__all__ = ["KINDS", "parse_deck", "read_deck", "deck_schema", "default_deck"]

#: Deck kinds → their models (`kind = "..."`, the first key of a deck).
KINDS: dict[str, type[DeckTable]] = {
    "single": SingleDeck,
    "paper": PaperDeck,
    "risk": RiskDeck,
    "sensitivity": SensitivityDeck,
    "cwc": CWCDeck,
}


def _kinds() -> str:
    return " | ".join(f'"{k}"' for k in KINDS)


def parse_deck(
    text: str, source: str = "deck", kind: str | None = None, folder: str | None = None
) -> DeckTable:
    """The validated deck of TOML `text` (`source` names it in messages); with `kind`,
    a deck of another kind is refused. Relative file paths in the deck (`wind.file`) are
    taken in `folder`, by default the folder of `source` when that is a file, else the
    current folder. Raises `DeckError` (one line)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise DeckError(f"{source}: not valid TOML: {err}") from None
    found = data.get("kind")
    if found is None:
        raise DeckError(f"{source}: missing key kind (the deck's first line); allowed: {_kinds()}")
    if found not in KINDS:
        near = difflib.get_close_matches(str(found), list(KINDS), n=1)
        hint = f' (did you mean "{near[0]}"?)' if near else ""
        raise DeckError(f"{source}: kind = {found!r}{hint}; allowed: {_kinds()}")
    if kind is not None and found != kind:
        raise DeckError(f"{source} is a {found} deck; allowed: a {kind} deck (`cwjax init {kind}`)")
    model = KINDS[found]
    if folder is None and Path(source).is_file():
        folder = str(Path(source).resolve().parent)
    try:
        return model.model_validate(data, context={"folder": folder})
    except ValidationError as err:
        raise deck_error(err, model, source) from None


def read_deck(path: str | os.PathLike, kind: str | None = None) -> DeckTable:
    """`parse_deck` of the file at `path` (an `OSError` if it cannot be read)."""
    return parse_deck(Path(path).read_text(encoding="utf-8"), os.fspath(path), kind)


def default_deck(kind: str) -> DeckTable:
    """The deck of `kind` with every default (`SingleDeck`: case A's speed written out)."""
    if kind not in KINDS:
        raise DeckError(f"deck kind {kind!r}; allowed: {_kinds()}")
    if kind == "single":
        return SingleDeck.model_validate({"kind": "single", "run": {"speed_m_s": 44.704}})
    return KINDS[kind]()


def deck_schema() -> dict:
    """The JSON Schema of every deck kind (one of them, told apart by `kind`)."""
    union = Annotated[Union[tuple(KINDS.values())], Field(discriminator="kind")]  # noqa: UP007
    schema = TypeAdapter(union).json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "cwjax deck"
    return schema
