"""A tiny name -> builder registry, so adding an algorithm is one file plus one YAML."""

from __future__ import annotations

from collections.abc import Callable
from typing import Generic, TypeVar

from nrnh_torchrl.core.errors import ConfigError

T = TypeVar("T")


class Registry(Generic[T]):
    """Maps names to builders and raises a ConfigError listing the allowed names on a miss."""

    def __init__(self, kind: str) -> None:
        self.kind = kind
        self._items: dict[str, T] = {}

    @classmethod
    def of(cls, kind: str, items: dict[str, T]) -> Registry[T]:
        """A registry filled from an explicit table."""
        reg = cls(kind)
        reg._items.update(items)
        return reg

    def register(self, name: str) -> Callable[[T], T]:
        def deco(obj: T) -> T:
            if name in self._items:
                raise KeyError(f"{self.kind} {name!r} registered twice")
            self._items[name] = obj
            return obj

        return deco

    def get(self, name: str) -> T:
        if name not in self._items:
            raise ConfigError(f"unknown {self.kind} {name!r}; allowed: {', '.join(sorted(self._items))}")
        return self._items[name]

    def names(self) -> list[str]:
        return sorted(self._items)
