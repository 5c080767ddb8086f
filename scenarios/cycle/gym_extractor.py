"""A features extractor for Stable-Baselines3's ``MultiInputPolicy`` on the survival environment's
``Dict`` observation with the camera image (``camera_image=True``; the ``.[rl]`` extra).

SB3's default (``CombinedExtractor``) sends an image key through NatureCNN, whose 8 x 8 and
4 x 4 strided kernels need at least 36 x 36 pixels; the robot's camera is 16 x 80 (the paper's
blob vision needs no more). `SurvivalExtractor` gives the image a small CNN of its own (two
3 x 3 convolutions, each followed by a 2 x 2 max-pool, then a linear layer: 16 x 80 -> 4 x 20 x 32
-> ``image_features``) and passes every other key through as it is (flattened), then
concatenates them:

    from scenarios.cycle.gym_extractor import SurvivalExtractor
    PPO("MultiInputPolicy", env, policy_kwargs={"features_extractor_class": SurvivalExtractor})

The image arrives scaled to [0, 1]: SB3 divides an image key by 255 (``normalize_images``, its default).
"""

from __future__ import annotations

import gymnasium
import torch
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from torch import nn


class SurvivalExtractor(BaseFeaturesExtractor):
    """The ``camera`` key through a small CNN, every other key flattened (module docstring)."""

    def __init__(self, observation_space: gymnasium.spaces.Dict, image_features: int = 64):
        keys = [k for k in observation_space.spaces if k != "camera"]
        vector = sum(int(observation_space[k].shape[0]) for k in keys)
        has_camera = "camera" in observation_space.spaces
        super().__init__(observation_space, features_dim=vector + (image_features if has_camera else 0))
        self.keys = keys
        self.cnn = None
        if has_camera:
            channels, height, width = observation_space["camera"].shape
            self.cnn = nn.Sequential(
                nn.Conv2d(channels, 16, 3, padding=1),
                nn.ReLU(),
                nn.MaxPool2d(2),
                nn.Conv2d(16, 32, 3, padding=1),
                nn.ReLU(),
                nn.MaxPool2d(2),
                nn.Flatten(),
            )
            with torch.no_grad():
                n = self.cnn(torch.zeros(1, channels, height, width)).shape[1]
            self.cnn.append(nn.Linear(n, image_features))
            self.cnn.append(nn.ReLU())

    def forward(self, observations: dict[str, torch.Tensor]) -> torch.Tensor:
        parts = [observations[k].flatten(1) for k in self.keys]
        if self.cnn is not None:
            parts.append(self.cnn(observations["camera"].float()))
        return torch.cat(parts, dim=1)
