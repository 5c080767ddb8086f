"""Episode videos of a Gymnasium environment in render mode "rgb_array", through imageio's ffmpeg
(the ``.[video]`` or ``.[rl]`` extra): `EpisodeVideo`, in place of gymnasium's ``RecordVideo``,
which needs moviepy, and moviepy needs a Pillow older than the pinned one.

    env = EpisodeVideo(gymnasium.make("AdaptiveMotivation/SurvivalShort-v0", render_mode="rgb_array"), "videos")

Every ``every``-th episode (the first included) is written to ``folder/episode-<k>.mp4`` when it
ends, whole or not at all (`scenarios.store.files.atomic_path`); an episode cut short by a
``reset`` or ``close`` is written as it stands. ``fps``: the video's frames per second (10 by
default: the decision cycle's pace, real time); ``every_step``: one frame per that many steps.
"""

from __future__ import annotations

from pathlib import Path

import gymnasium
import imageio.v2 as imageio
import numpy as np

from ..store.files import atomic_path


class EpisodeVideo(gymnasium.Wrapper):
    """Writes the videos of ``env``'s episodes (module docstring)."""

    def __init__(self, env: gymnasium.Env, folder: str | Path, every: int = 1, fps: int = 10, every_step: int = 1):
        super().__init__(env)
        if env.render_mode != "rgb_array":
            raise ValueError(f"render_mode: EpisodeVideo needs 'rgb_array', got {env.render_mode!r}")
        for name, value in (("every", every), ("fps", fps), ("every_step", every_step)):
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ValueError(f"{name}: must be an integer >= 1, got {value!r}")
        self.folder, self.every, self.fps, self.every_step = Path(folder), every, fps, every_step
        self.folder.mkdir(parents=True, exist_ok=True)
        self.episode = -1
        self.frames: list[np.ndarray] | None = None
        self.steps = 0
        self.written: list[Path] = []

    def reset(self, **kwargs):
        self._write()
        out = self.env.reset(**kwargs)
        self.episode += 1
        self.steps = 0
        self.frames = [self.env.render()] if self.episode % self.every == 0 else None
        return out

    def step(self, action):
        out = self.env.step(action)
        self.steps += 1
        if self.frames is not None and (self.steps % self.every_step == 0 or out[2] or out[3]):
            self.frames.append(self.env.render())
        if out[2] or out[3]:
            self._write()
        return out

    def _write(self) -> None:
        frames, self.frames = self.frames, None
        if not frames:
            return
        path = self.folder / f"episode-{self.episode}.mp4"
        with atomic_path(path) as tmp:
            with imageio.get_writer(tmp, format="FFMPEG", mode="I", fps=self.fps, macro_block_size=16) as writer:
                for frame in frames:
                    writer.append_data(_even(frame))
        self.written.append(path)

    def close(self):
        self._write()
        super().close()


def _even(frame: np.ndarray) -> np.ndarray:
    """The frame padded to sides of a multiple of 16 pixels (libx264 and ffmpeg's macro blocks)."""
    h, w = frame.shape[:2]
    pad = ((0, -h % 16), (0, -w % 16), (0, 0))
    return np.pad(frame, pad) if any(p[1] for p in pad) else frame
