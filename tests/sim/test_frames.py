"""The dashboard's pictures of each task's env: RGB images that show the state, and their PNG encoding."""

from __future__ import annotations

import io

import numpy as np
import pytest
from linguafluid.bus.session import MAX_MESSAGE_BYTES
from linguafluid.sim import frames
from linguafluid.sim.batch import EnvBatch
from linguafluid.sim.tasks import TASKS
from PIL import Image


def red_pixels(image: np.ndarray) -> np.ndarray:
    return (image[..., 0] > 150) & (image[..., 1] < 80) & (image[..., 2] < 80)


def test_pendulum_frame_puts_the_bob_where_the_angle_says() -> None:
    env = TASKS["pendulum"].make()
    env.reset(seed=0)
    env.unwrapped.state = np.array([0.0, 0.0])  # upright
    upright = red_pixels(TASKS["pendulum"].frame(env))
    env.unwrapped.state = np.array([np.pi / 2, 0.0])  # counter-clockwise from upright: the bob to the left
    left = red_pixels(TASKS["pendulum"].frame(env))
    half = upright.shape[0] // 2
    assert upright[:half].sum() > 100 and upright[half:].sum() == 0
    assert left[:, :half].sum() > 100 and left[:, half:].sum() == 0


@pytest.mark.parametrize("task", sorted(TASKS))
def test_every_task_draws_a_frame_that_encodes_as_png(task: str) -> None:
    env = TASKS[task].make()
    env.reset(seed=1)
    env.step(env.action_space.sample())
    image = TASKS[task].frame(env)
    assert image.dtype == np.uint8 and image.ndim == 3 and image.shape[2] == 3
    assert image.std() > 0  # not a blank picture
    encoded = frames.png(image)
    decoded = np.asarray(Image.open(io.BytesIO(encoded)))
    np.testing.assert_array_equal(decoded, image)
    # a frame travels on Zenoh, whose sessions drop messages over MAX_MESSAGE_BYTES: even raw, it fits with room
    assert len(encoded) <= image.nbytes + 4096 and image.nbytes < MAX_MESSAGE_BYTES // 4


@pytest.mark.parametrize("task", sorted(TASKS))
def test_a_workers_batch_draws_its_first_env(task: str) -> None:
    """The worker draws the first env of its vector env (SyncVectorEnv's own env, or a batched env's view of it):
    the same picture as a single env seeded and stepped alike."""
    batch = EnvBatch(TASKS[task].make_vec(2))
    batch.reset(seeds=[3, 4])
    action = batch.action_space.high * 0.5
    batch.step(np.stack([action, action]))
    single = TASKS[task].make()
    single.reset(seed=3)
    single.step(action)
    picture = TASKS[task].frame(batch.first_env())
    np.testing.assert_array_equal(picture, TASKS[task].frame(single))
    assert picture.std() > 0
