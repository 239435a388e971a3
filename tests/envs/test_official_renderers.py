"""Our frames against independent renderers that run here (docs/official-mode.md, Rendering):
Wall's resize against torch's bilinear interpolation (torchvision's Resize on tensors), MetaWorld
against MetaWorld's own MuJoCo renderer (gymnasium's), Push-T against pymunk's pygame drawing of
the same space. PointMaze's official renderer is mujoco-py, which cannot run here: unverified."""

from __future__ import annotations

import os
import warnings

import numpy as np
import torch

from arcbench.envs.metaworld import CAMERA, CAMERA_POS, TASK, MetaWorldEnv
from arcbench.envs.pusht import COLORS, GOAL_POSE, PushTEnv, Sim, tee_polygons
from arcbench.envs.wall import IMG, WallEnv


def test_wall_frames_are_torch_bilinear_resizes_of_the_65px_world() -> None:
    env = WallEnv()
    states = np.array([[20.0, 41.0], [33.3, 30.2], [50.5, 8.1]])
    native = torch.from_numpy(env.render(states, IMG)).permute(0, 3, 1, 2).double()
    resized = torch.nn.functional.interpolate(
        native, size=(224, 224), mode="bilinear", align_corners=False, antialias=False
    )
    reference = resized.round().clamp(0, 255).permute(0, 2, 3, 1).numpy().astype(int)
    ours = env.render(states, 224).astype(int)
    assert np.abs(ours - reference).max() <= 1  # rounding of float64 vs torch's float64 only


def test_metaworld_frames_are_metaworlds_own_renderer_without_shadows() -> None:
    """Identical pixels with shadows and multisampling off (our setting); the residual against
    the official defaults (shadows on, 4x multisampling) is printed."""
    from gymnasium.envs.mujoco.mujoco_rendering import MujocoRenderer

    env = MetaWorldEnv()
    import metaworld
    import mujoco

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        start = env.random_start(np.random.default_rng(3))
        ours = env.render(start[None], 64)[0].astype(int)
        bench = metaworld.MT1(TASK, seed=0)
        ref = bench.train_classes[TASK]()
        ref.set_task(bench.train_tasks[0])
        ref.reset()
    model, data = ref.model, ref.data
    model.cam_pos[model.camera(CAMERA).id] = CAMERA_POS
    mujoco.mj_setState(model, data, start[: env.n_int], mujoco.mjtState.mjSTATE_INTEGRATION)
    model.site_pos[model.site("goal").id] = env.target(start[None])[0]
    mujoco.mj_forward(model, data)
    camera = model.camera(CAMERA).id

    def frame() -> np.ndarray:
        renderer = MujocoRenderer(model, data, width=64, height=64, camera_id=camera)
        try:
            return renderer.render("rgb_array")[::-1].astype(int)
        finally:
            renderer.close()

    defaults = frame()
    model.vis.quality.shadowsize = 0
    model.vis.quality.offsamples = 0
    model.light_castshadow[:] = 0
    np.testing.assert_array_equal(ours, frame())
    env.close()
    print(
        f"MetaWorld vs the official render defaults: mean |diff| {np.abs(ours - defaults).mean():.2f}"
        f"/255, {(np.abs(ours - defaults).max(-1) > 16).mean():.1%} of pixels off by > 16"
    )


def _classes(image: np.ndarray) -> np.ndarray:
    """Per pixel: 0 background, 1 goal (green), 2 agent (blue), 3 block, walls and outlines."""
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    green = (g > r + 50) & (g > b + 50)
    blue = (b > r + 60) & (b > g + 40)
    return np.select([image.min(-1) > 245, green, blue], [0, 1, 2], 3)


def test_pusht_frames_match_pymunks_pygame_drawing_of_the_same_space() -> None:
    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    import pygame
    import pymunk.pygame_util

    sim = Sim(np.array([150.0, 400.0, 300.0, 150.0, 0.7, 0.0, 0.0]))
    surface = pygame.Surface((512, 512))
    surface.fill((255, 255, 255))
    for poly in tee_polygons(*GOAL_POSE):
        pygame.draw.polygon(surface, COLORS["goal"], [tuple(p) for p in poly])
    for shape in sim.space.shapes:
        part = "wall" if shape.body is sim.space.static_body else "block"
        shape.color = (*COLORS["agent" if shape.body is sim.agent else part], 255)
    options = pymunk.pygame_util.DrawOptions(surface)
    options.flags = pymunk.SpaceDebugDrawOptions.DRAW_SHAPES
    sim.space.debug_draw(options)
    reference = _classes(pygame.surfarray.array3d(surface).transpose(1, 0, 2).astype(int))
    ours = _classes(PushTEnv().render(sim.state()[None], 512)[0].astype(int))
    agree = (ours == reference).mean()
    iou = [
        ((ours == k) & (reference == k)).sum() / ((ours == k) | (reference == k)).sum()
        for k in range(4)
    ]
    print(
        f"Push-T vs pygame: {agree:.2%} of pixels in the same class; IoU per class {np.round(iou, 3)}"
    )
    assert agree > 0.98 and min(iou) > 0.8  # the residual is at edges (outlines, antialiasing)
