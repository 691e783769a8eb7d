"""What an invalid scene raises: one :class:`SceneError` listing every :class:`Problem`."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from seawall.errors import InputError


@dataclass(frozen=True, slots=True)
class Problem:
    """One validation problem: dotted TOML name, the offending value, the rule it breaks."""

    field: str
    value: Any
    rule: str

    def __str__(self) -> str:
        return f"{self.field} = {self.value!r}: {self.rule}"


class SceneError(InputError):
    """Invalid scene.  ``problems`` lists every problem found; the message shows them all."""

    def __init__(self, problems: list[Problem], scene: str | None = None,
                 source: str | None = None):
        self.problems = list(problems)
        self.scene = scene
        self.source = source
        where = " ".join(p for p in (f"'{scene}'" if scene else "",
                                     f"from {source}" if source else "") if p)
        n = len(self.problems)
        head = f"invalid scene{(' ' + where) if where else ''}: {n} problem{'s' * (n != 1)}"
        super().__init__("\n  ".join([head, *map(str, self.problems)]))

    @property
    def fields(self) -> list[str]:
        """The dotted names of the offending fields, in report order."""
        return [p.field for p in self.problems]
