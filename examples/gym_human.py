"""PyBullet's own window through the Gymnasium environment (render_mode="human"); on a headless machine:

    xvfb-run -a -s "-screen 0 1024x768x24" python examples/gym_human.py

Steps 15 s of the survival task with the robot's own mind and saves what the GUI client renders
(through its OpenGL renderer) to /tmp/human_gui.png.
"""

import gymnasium
import numpy as np
import pybullet as pb

env = gymnasium.make("AdaptiveMotivation/Survival-v0", render_mode="human", action_mode="agent", duration_s=30.0)
obs, info = env.reset(seed=3)
for _ in range(150):
    obs, r, term, trunc, info = env.step(env.action_space.sample())
    env.render()
    if term or trunc:
        break
client = env.unwrapped.parts.body.world.client
w, h, rgb, _, _ = pb.getCameraImage(800, 600, renderer=pb.ER_BULLET_HARDWARE_OPENGL, physicsClientId=client)
import imageio.v2 as imageio  # noqa: E402 (only this example's last step needs it)

imageio.imwrite("/tmp/human_gui.png", np.asarray(rgb, dtype=np.uint8).reshape(h, w, 4)[:, :, :3])
print("stepped", info["time_s"], "E", round(info["E"], 3), "action", info["action"], flush=True)
env.close()
