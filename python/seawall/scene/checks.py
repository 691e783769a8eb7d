"""The state scene validation carries through its passes (:class:`Checks`: the problems
found, the bad fields, the values of pass 1) and the lengths its rules share, computed from
those values (v = checks.val.get).  Used by validate.py and paddle_rules.py."""

from __future__ import annotations

from typing import Any, Callable

from seawall.scene.problems import Problem

__all__ = ["Checks", "fmt", "x_wall", "y_bed_wall", "y_swl", "depth_paddle"]


class Checks:
    """The problems found so far, the fields that are bad, the values that passed pass 1."""

    def __init__(self) -> None:
        self.problems: list[Problem] = []
        self.bad: set[str] = set()
        self.val: dict[str, Any] = {}
        self.has_paddle = False
        self.by_waves = False  # the paddle given by the waves it must make (wave_height, period)
        self.form = "eq6"  # scene.paddle.paddle_form
        self.paddle = None  # the PaddleLaw (a table form's motion is computed from it)
        self.stroke: float | None = None  # a table form's largest |displacement| [m]

    def add(self, name: str, value: Any, rule: str) -> None:
        self.problems.append(Problem(name, value, rule))
        self.bad.add(name)

    def check(self, name: str, ok: Callable[[], bool], rule: str, *deps: str) -> None:
        """Report `name` with `rule` unless ok(); skip if name or a dependency is bad."""
        if any(n in self.bad or n not in self.val for n in (name, *deps)):
            return
        try:
            passed = ok()
        except (ArithmeticError, ValueError) as err:  # e.g. a stroke that overflows
            self.add(name, self.val[name], f"{rule} (it cannot be computed: {err})")
            return
        if not passed:
            self.add(name, self.val[name], rule)

    def positive(self, *names: str) -> None:
        for n in names:
            self.check(n, lambda n=n: self.val[n] > 0, "must be > 0")


def fmt(fn: Callable[[], float]) -> str:
    """Format a number computed by fn() for a message; '?' if it cannot be computed."""
    try:
        return f"{fn():.6g}"
    except Exception:  # a dependency is bad; the rule using it is skipped anyway
        return "?"


def x_wall(v) -> float:
    return v("geometry.x0") + v("geometry.L")


def y_bed_wall(v) -> float:
    return v("geometry.slope") * max(0.0, x_wall(v) - v("geometry.x_toe"))


def y_swl(v) -> float:
    return y_bed_wall(v) + v("geometry.ds")


def depth_paddle(v) -> float:
    return y_swl(v) - v("geometry.slope") * max(0.0, v("geometry.x0") - v("geometry.x_toe"))
