"""Training the local stand-ins: encoder pre-training, then the predictor on frozen latents.

1. Encoder (the DINOv2 role): the DINOv2 module class at a small configuration, pre-trained with
   a masked-latent objective in the I-JEPA family: patches inside random blocks are replaced by
   the mask token in the student's input, a small head predicts the EMA teacher's (layer-normed)
   tokens at those positions, and the EMA teacher is kept as the frozen encoder. The encoder-swap
   variants change only this step: a V-JEPA-role encoder pre-trained on clips with tube masks
   (`pretrain_video_encoder`) and a random-init frozen control (`random_encoder`).
2. Latents of the whole dataset are encoded once and cached.
3. Predictor: the AdaLN predictor (same code as the official one, smaller) and its proprio
   encoder, trained on windows of `hist` frames with teacher forcing plus a multi-step rollout
   loss (the last prediction fed back, as JEPA-WM's 2-step rollout training).

Everything is seeded through `torch.Generator`s derived from the config seed; with the thread
count fixed and deterministic algorithms on, the same config gives the same weights. Each loop
keeps its state in the job's resume folder as it goes (`arcbench.models.training_state`), so a
stopped job goes on where it was and still ends with those weights.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from arcbench.infra.resume import Resume
from arcbench.models.dinov2 import DinoVisionTransformer, ViTConfig, normalise_images
from arcbench.models.predictor_adaln import ProprioEncoder
from arcbench.models.training_state import TrainingState

Progress = Callable[[int], None] | None
KEEPS = 20  # how many times an encoder's pre-training keeps its state (at even steps)


def init_weights(module: nn.Module, generator: torch.Generator) -> None:
    """Truncated-normal(0.02) linear/conv weights, zero biases, unit norms; ViT conventions."""
    for name, param in sorted(module.named_parameters()):
        with torch.no_grad():
            if name.endswith("bias") or "mask_token" in name:
                param.zero_()
            elif name.endswith("weight") and param.ndim == 1:
                param.fill_(1.0)
            elif "gamma" in name:
                param.fill_(0.1)
            else:
                param.copy_(torch.randn(param.shape, generator=generator).clamp_(-2, 2) * 0.02)


def block_masks(
    batch: int, grid: int, generator: torch.Generator, ratio: tuple[float, float] = (0.25, 0.5)
) -> torch.Tensor:
    """bool [batch, grid * grid]: one random rectangle per image covering `ratio` of the patches."""
    masks = torch.zeros(batch, grid, grid, dtype=torch.bool)
    for i in range(batch):
        area = (
            grid
            * grid
            * (ratio[0] + (ratio[1] - ratio[0]) * torch.rand((), generator=generator).item())
        )
        aspect = math.exp((torch.rand((), generator=generator).item() - 0.5) * math.log(3.0))
        h = max(1, min(grid, round(math.sqrt(area * aspect))))
        w = max(1, min(grid, round(area / h)))
        top = int(torch.randint(0, grid - h + 1, (), generator=generator))
        left = int(torch.randint(0, grid - w + 1, (), generator=generator))
        masks[i, top : top + h, left : left + w] = True
    return masks.reshape(batch, -1)


def _step(opt: torch.optim.Optimizer, loss: torch.Tensor, lr: float, step: int, total: int) -> None:
    """One optimiser step at a linear-warm-up (10 %) then cosine learning rate."""
    for group in opt.param_groups:
        group["lr"] = (
            lr
            * min(1.0, (step + 1) / max(1, total // 10))
            * 0.5
            * (1 + math.cos(math.pi * step / total))
        )
    opt.zero_grad(set_to_none=True)
    loss.backward()
    opt.step()


def _resumed(state: TrainingState, progress: Progress, per_unit: int = 1) -> int:
    """Where a loop starts: the units a stopped run kept (0 if none), shown on the progress bar."""
    done = state.restore()
    if progress is not None and done:
        progress(done * per_unit)
    return done


def _done(state: TrainingState, done: int, progress: Progress) -> None:
    """After an encoder step: keep the state when due, advance the progress bar."""
    state.keep(done)
    if progress is not None:
        progress(1)


@torch.no_grad()
def _ema(teacher: nn.Module, student: nn.Module, step: int, total: int) -> None:
    """EMA target update with the momentum rising 0.996 -> 1 on a cosine."""
    momentum = 1.0 - (1.0 - 0.996) * 0.5 * (1 + math.cos(math.pi * step / total))
    for t_param, s_param in zip(teacher.parameters(), student.parameters(), strict=True):
        t_param.mul_(momentum).add_(s_param.detach(), alpha=1.0 - momentum)


def pretrain_encoder(
    images: np.ndarray,
    config: ViTConfig,
    steps: int,
    batch: int,
    lr: float,
    seed: int,
    progress: Progress = None,
    device: str = "cpu",
    resume: Resume | None = None,
) -> DinoVisionTransformer:
    """Masked-latent pre-training against an EMA target; returns the (frozen) EMA encoder.

    `images` uint8 [M, H, W, 3] at the model's input size.
    """
    gen = torch.Generator().manual_seed(seed)
    student = DinoVisionTransformer(config)
    init_weights(student, gen)
    teacher = copy.deepcopy(student).requires_grad_(False)
    dim = config.embed_dim
    head = nn.Sequential(nn.Linear(dim, 2 * dim), nn.GELU(), nn.Linear(2 * dim, dim))
    init_weights(head, gen)
    student.to(device)
    teacher.to(device)
    head.to(device)
    params = list(student.parameters()) + list(head.parameters())
    opt = torch.optim.AdamW(params, lr=lr, weight_decay=0.05)
    parts = {"student": student, "teacher": teacher, "head": head}
    state = TrainingState(resume, parts, opt, gen, "steps", steps // KEEPS)
    grid = config.img_size // config.patch_size
    for step in range(_resumed(state, progress), steps):
        idx = torch.randint(0, len(images), (batch,), generator=gen).numpy()
        x = normalise_images(torch.from_numpy(images[idx]).to(device))
        masks = block_masks(batch, grid, gen).to(device)
        with torch.no_grad():
            target = F.layer_norm(teacher.patch_tokens(x), (dim,))
        pred = head(student.forward_features(x, masks=masks)["x_norm_patchtokens"])
        loss = F.mse_loss(pred[masks], target[masks])
        _step(opt, loss, lr, step, steps)
        _ema(teacher, student, step, steps)
        _done(state, step + 1, progress)
    return teacher.cpu().eval()


def _temporal_head(config: ViTConfig) -> nn.ModuleDict:
    """The video objective's head: one transformer layer over the tokens of both frames (so a
    masked token can be predicted from the other frame), then a linear map to the target."""
    dim = config.embed_dim
    layer = nn.TransformerEncoderLayer(
        dim,
        nhead=config.num_heads,
        dim_feedforward=2 * dim,
        batch_first=True,
        norm_first=True,
        dropout=0.0,
    )
    return nn.ModuleDict(
        {
            "mix": nn.TransformerEncoder(layer, num_layers=1, enable_nested_tensor=False),
            "out": nn.Linear(dim, dim),
        }
    )


def pretrain_video_encoder(
    clips: np.ndarray,
    config: ViTConfig,
    steps: int,
    batch: int,
    lr: float,
    seed: int,
    progress: Progress = None,
    device: str = "cpu",
    resume: Resume | None = None,
) -> DinoVisionTransformer:
    """The V-JEPA role: the same frame encoder, pre-trained on two-frame clips with a
    spatio-temporal masked-latent objective. The same block is masked in both frames (a tube),
    and a small temporal head sees the student tokens of both frames with a frame embedding, so
    predicting a masked token has to draw on the other frame. EMA target, as `pretrain_encoder`.

    `clips` uint8 [T, F, H, W, 3]: consecutive model frames of each trajectory.
    """
    gen = torch.Generator().manual_seed(seed)
    student = DinoVisionTransformer(config)
    init_weights(student, gen)
    teacher = copy.deepcopy(student).requires_grad_(False)
    dim = config.embed_dim
    head = _temporal_head(config)
    frame_embed = nn.Parameter(torch.zeros(2, 1, dim))
    init_weights(head, gen)
    for module in (student, teacher, head):
        module.to(device)
    frame_embed = nn.Parameter(frame_embed.detach().to(device))
    opt = torch.optim.AdamW(
        [*student.parameters(), *head.parameters(), frame_embed], lr=lr, weight_decay=0.05
    )
    parts = {"student": student, "teacher": teacher, "head": head, "frame_embed": frame_embed}
    state = TrainingState(resume, parts, opt, gen, "steps", steps // KEEPS)
    grid = config.img_size // config.patch_size
    n_traj, n_frames = clips.shape[:2]
    for step in range(_resumed(state, progress), steps):
        traj = torch.randint(0, n_traj, (batch,), generator=gen).numpy()
        first = torch.randint(0, n_frames - 1, (batch,), generator=gen).numpy()
        pair = np.stack([clips[traj, first], clips[traj, first + 1]], axis=1)  # [B, 2, H, W, 3]
        x = normalise_images(torch.from_numpy(pair.reshape(-1, *pair.shape[2:])).to(device))
        masks = block_masks(batch, grid, gen).to(device).repeat_interleave(2, dim=0)  # a tube
        with torch.no_grad():
            target = F.layer_norm(teacher.patch_tokens(x), (dim,))
        tokens = student.forward_features(x, masks=masks)["x_norm_patchtokens"]
        tokens = tokens.reshape(batch, 2, -1, dim) + frame_embed[None]
        mixed = head["mix"](tokens.reshape(batch, -1, dim)).reshape(batch * 2, -1, dim)
        loss = F.mse_loss(head["out"](mixed)[masks], target[masks])
        _step(opt, loss, lr, step, steps)
        _ema(teacher, student, step, steps)
        _done(state, step + 1, progress)
    return teacher.cpu().eval()


def random_encoder(config: ViTConfig, seed: int) -> DinoVisionTransformer:
    """The control: the same architecture at its random initialisation, frozen untrained."""
    encoder = DinoVisionTransformer(config)
    init_weights(encoder, torch.Generator().manual_seed(seed))
    return encoder.eval()


@torch.inference_mode()
def encode_frames(
    encoder: nn.Module, images: np.ndarray, batch: int = 128, device: str = "cpu"
) -> np.ndarray:
    """uint8 [..., H, W, 3] -> float32 patch tokens [..., N, E] (the cached latents), through
    the encoder's `patch_tokens` (DINOv2's, or a released V-JEPA encoder's)."""
    flat = images.reshape(-1, *images.shape[-3:])
    encoder = encoder.to(device).eval()
    out = [
        encoder.patch_tokens(
            normalise_images(torch.from_numpy(flat[i : i + batch]).to(device))
        ).cpu()
        for i in range(0, len(flat), batch)
    ]
    tokens = torch.cat(out).numpy()
    return tokens.reshape(*images.shape[:-3], *tokens.shape[-2:])


def _window_loss(
    predictor: nn.Module,
    z: torch.Tensor,
    p: torch.Tensor,
    a: torch.Tensor,
    hist: int,
    rollout_steps: int,
) -> torch.Tensor:
    """Loss of one batch of windows: visual + proprio-feature MSE of the teacher-forced outputs,
    then of each rollout step fed its own predictions (proprio targets detached). A rollout
    step's loss reads only its last frame, so it is computed `last_only`: the same outputs, and
    its last block skips the other frames' residual and MLP (30% of that call's time).

    z [B, span+1, N, E] frozen latents, p [B, span+1, N, P] proprio features, a [B, span, A].
    """
    target_p = p.detach()
    out_v, out_p = predictor(z[:, :hist], a[:, :hist], p[:, :hist])
    loss = F.mse_loss(out_v, z[:, 1 : hist + 1]) + F.mse_loss(out_p, target_p[:, 1 : hist + 1])
    ctx_v, ctx_p = z[:, :hist], p[:, :hist]
    last_v, last_p = out_v[:, -1:], out_p[:, -1:]
    for r in range(1, rollout_steps):
        ctx_v = torch.cat([ctx_v[:, 1:], last_v], dim=1)
        ctx_p = torch.cat([ctx_p[:, 1:], last_p], dim=1)
        last_v, last_p = predictor(ctx_v, a[:, r : r + hist], ctx_p, last_only=True)
        loss = (
            loss
            + F.mse_loss(last_v[:, 0], z[:, hist + r])
            + F.mse_loss(last_p[:, 0], target_p[:, hist + r])
        )
    return loss


def _windows(n_traj: int, n_frames: int, span: int) -> np.ndarray:
    """int64 [W, 2]: (trajectory, first frame) of every training window of `span + 1` frames."""
    return np.array([(t, s) for t in range(n_traj) for s in range(n_frames - span)], dtype=np.int64)


def train_predictor(
    latents: np.ndarray,
    proprio: np.ndarray,
    actions: np.ndarray,
    predictor: nn.Module,
    prop_enc: ProprioEncoder,
    epochs: int,
    batch: int,
    lr: float,
    seed: int,
    hist: int = 3,
    rollout_steps: int = 2,
    progress: Progress = None,
    device: str = "cpu",
    resume: Resume | None = None,
) -> tuple[nn.Module, ProprioEncoder]:
    """Initialise and train a predictor (JEPA-WM's AdaLN, or DINO-WM's ViT on the encoder
    swap's released backbones: the same call) with its proprio encoder on all windows of
    `hist + rollout_steps - 1` frames.

    latents [T, F, N, E] (frozen), proprio [T, F, p] and model actions [T, F - 1, A], both
    already normalised. Loss per frame: visual MSE + proprio-feature MSE (targets from the
    proprio encoder, detached), over the teacher-forced outputs and each rollout step.
    """
    gen = torch.Generator().manual_seed(seed)
    init_weights(predictor, gen)
    init_weights(prop_enc, gen)
    predictor.to(device).train()
    prop_enc.to(device).train()
    opt = torch.optim.AdamW(
        list(predictor.parameters()) + list(prop_enc.parameters()), lr=lr, weight_decay=0.01
    )
    span = hist + rollout_steps - 1
    n_traj, n_frames = latents.shape[:2]
    windows = _windows(n_traj, n_frames, span)
    tokens = latents.shape[2]
    z_all = torch.from_numpy(latents)
    p_all = torch.from_numpy(proprio).float()
    a_all = torch.from_numpy(actions).float()
    steps_per_epoch = max(1, len(windows) // batch)
    total = epochs * steps_per_epoch
    parts = {"predictor": predictor, "prop_enc": prop_enc}
    state = TrainingState(resume, parts, opt, gen, "epochs")
    first = _resumed(state, progress, steps_per_epoch)  # kept at epoch ends: the order is drawn
    step = first * steps_per_epoch
    for epoch in range(first, epochs):
        order = torch.randperm(len(windows), generator=gen).numpy()
        for k in range(steps_per_epoch):
            sel = windows[order[k * batch : (k + 1) * batch]]
            frame_idx = sel[:, 1:2] + np.arange(span + 1)[None]
            z = z_all[sel[:, :1], frame_idx].to(device)  # [B, span+1, N, E]
            p = prop_enc(p_all[sel[:, :1], frame_idx].to(device), tokens)
            a = a_all[sel[:, :1], frame_idx[:, :span]].to(device)
            loss = _window_loss(predictor, z, p, a, hist, rollout_steps)
            _step(opt, loss, lr, step, total)
            step += 1
            if progress is not None:
                progress(1)
        state.keep(epoch + 1)
    return predictor.cpu().eval(), prop_enc.cpu().eval()
