"""Real-time mode: a stateful retargeter that takes one frame and returns one command."""

from .retargeter import RealtimeRetargeter

__all__ = ["RealtimeRetargeter"]
