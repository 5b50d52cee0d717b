"""The near key for an unknown one in an input file: ``L_dA`` -> ``did you mean 'L_da'?``.

The known keys at the place of the error are read from the pydantic schema itself (the model the file
was validated against, walked along the error's location), so a suggestion never names a key that
is not allowed there. Matching is :func:`difflib.get_close_matches` on lower-cased names.
"""

from __future__ import annotations

import difflib
import typing

from pydantic import BaseModel

#: how alike an unknown key and a known one must be to be suggested (difflib's ratio)
CUTOFF = 0.6


def _models(tp) -> list[type[BaseModel]]:
    """The pydantic models a field's annotation can hold (through Optional, unions, tuples, lists)."""
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return [tp]
    out: list[type[BaseModel]] = []
    for a in typing.get_args(tp):
        out += _models(a)
    return out


def keys_at(model: type[BaseModel], loc: tuple) -> list[str]:
    """The keys the schema ``model`` allows in the mapping that holds ``loc[-1]``.

    Parameters
    ----------
    model : pydantic model class
        The top-level schema (``AirplaneFile``, ``Campaign``).
    loc : tuple
        A pydantic error location, e.g. ``("derivatives", "L_dA")`` or ``("studies", 0, "de_dg")``.

    Returns
    -------
    list of str
        The field names (and aliases) allowed there; empty where the walk cannot follow the schema.
    """
    models = [model]
    for part in loc[:-1]:
        if isinstance(part, int):
            continue  # an item of a tuple or list: same models
        tagged = [m for m in models if m.__name__ == part]  # pydantic names a union member by its class
        if tagged:
            models = tagged
            continue
        models = [sub for m in models if part in m.model_fields for sub in _models(m.model_fields[part].annotation)]
    keys = set()
    for m in models:
        for name, f in m.model_fields.items():
            keys.add(name)
            if f.alias:
                keys.add(f.alias)
    return sorted(keys)


def did_you_mean(model: type[BaseModel], loc: tuple) -> str:
    """``"; did you mean 'L_da'?"`` for the unknown key ``loc[-1]``, or ``""`` when no known key is near."""
    if not loc or not isinstance(loc[-1], str):
        return ""
    known = keys_at(model, tuple(loc))
    by_lower = {k.lower(): k for k in known}
    near = difflib.get_close_matches(loc[-1].lower(), list(by_lower), n=1, cutoff=CUTOFF)
    return f"; did you mean '{by_lower[near[0]]}'?" if near else ""
