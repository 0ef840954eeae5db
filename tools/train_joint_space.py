#!/usr/bin/python3
"""Trains the paper's motion-KP joint space (issue 20; section 4.2 and
appendix D of the Kinematic Phrases paper) on a kpe corpus and exports it as
one kpe weights file.

  /usr/bin/python3 tools/train_joint_space.py --corpus train.h5 --out RUN_DIR [options]
  /usr/bin/python3 tools/train_joint_space.py --resume RUN_DIR/checkpoint.pt --export model.h5 --steps 0

Data (tools/joint_space_data.py, through the kpe module, PYTHONPATH=build/python):
random windows of 30-150 frames at 15 fps, the representation of
engine/joint/motion_representation.h (normalised by the training data's mean
and std) and the KP of the same frames. Model (tools/joint_space_model.py): a
motion VAE and a KP VAE, TEMOS-style encoders and ACTOR-style decoders that
decode from [z_m], [z_p] or [z_m, z_p] (one of the three drawn per sample and
step).

Self-supervised masking: each sample's KP input has a share r ~ U[0, 0.2) of
its phrases set to 0, the unit drawn per sample: single cells (frame,
phrase), whole phrase columns, or whole frames. The targets stay whole.
Losses: reconstruction, L1 on the normalised representation, on the KP
decoder's output against the -1/0/1 targets and on the canonical joints
(metres); KL of both posteriors to N(0, I) (weight --kl); distribution
alignment, the symmetric KL between the motion and KP posteriors (--kl);
embedding alignment, smooth L1 between z_m and z_p (--align). The paper's
mesh-vertex term needs a body model and is left out.

Defaults are the paper's: 4 layers, latent (d_model) 256, batch 288, AdamW
1e-4. Checkpoints (RUN_DIR/checkpoint.pt, every --checkpoint-every steps and
at the end) hold the model, the optimiser, the random states and the
normalisation; --resume goes on from one. Losses go to stdout as JSON lines.
--export OUT.h5 writes the weights file (docs/file-layouts.md#joint-space-model)
after training (--steps 0: export a checkpoint as it is).
"""
import argparse
import json
import os
import random
import sys
import time

import numpy as np
import torch
import torch.nn.functional as F

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from joint_space_data import Clips, joints_of_features  # noqa: E402
from joint_space_model import JointSpace, kl_between, kl_to_prior, sample  # noqa: E402
from joint_space_export import export  # noqa: E402

KP_DIM = 392
MAX_MASK_SHARE = 0.2


def parse_arguments(argv):
    p = argparse.ArgumentParser(prog="train_joint_space.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--corpus", help="the training corpus (kpe import)")
    p.add_argument("--out", help="run folder: checkpoint.pt")
    p.add_argument("--resume", help="a checkpoint to go on from (its configuration is kept)")
    p.add_argument("--export", help="write the weights file OUT.h5 at the end")
    p.add_argument("--steps", type=int, default=100000, help="optimiser steps in all (a resumed run counts its own)")
    p.add_argument("--minutes", type=float, default=0.0, help="stop after this long (0: no limit)")
    p.add_argument("--batch", type=int, default=288)
    p.add_argument("--d-model", type=int, default=256)
    p.add_argument("--nhead", type=int, default=4)
    p.add_argument("--layers", type=int, default=4)
    p.add_argument("--ff", type=int, default=1024)
    p.add_argument("--dropout", type=float, default=0.1)
    p.add_argument("--lr", type=float, default=1e-4)
    p.add_argument("--weight-decay", type=float, default=0.01)
    p.add_argument("--kl", type=float, default=1e-5, help="weight of the KL and distribution-alignment terms")
    p.add_argument("--align", type=float, default=1e-5, help="weight of the embedding-alignment term")
    p.add_argument("--min-frames", type=int, default=30)
    p.add_argument("--max-frames", type=int, default=150)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=0, help="torch CPU threads (0: torch's default)")
    p.add_argument("--device", default="auto", help="auto (cuda when available), cpu or cuda")
    p.add_argument("--log-every", type=int, default=10)
    p.add_argument("--checkpoint-every", type=int, default=50)
    p.add_argument("--stats-windows", type=int, default=4000, help="windows the normalisation is measured on")
    args = p.parse_args(argv)
    if not args.resume and not (args.corpus and args.out):
        p.error("--corpus and --out (or --resume) are required")
    return args


def seed_everything(seed):
    random.seed(seed)
    np.random.seed(seed)
    torch.manual_seed(seed)


def normalisation(clips, rng, windows):
    """Mean and std [51] of the features over random windows; a column that
    never varies (a joint the skeleton lacks) gets std 1."""
    features, _, mask = clips.batch(clips.windows(rng, windows))
    rows = features[mask].double()
    mean, std = rows.mean(0), rows.std(0)
    std[std < 1e-6] = 1.0
    return mean.float(), std.float()


def masked_kp(kp, mask, generator):
    """kp [B, T, 392] with a share r ~ U[0, 0.2) of each sample's phrases set
    to 0: cells, phrase columns or frames, drawn per sample."""
    batch, frames, phrases = kp.shape
    share = torch.rand(batch, 1, 1, generator=generator) * MAX_MASK_SHARE
    unit = torch.randint(0, 3, (batch, 1, 1), generator=generator)
    cells = torch.rand(batch, frames, phrases, generator=generator)
    columns = torch.rand(batch, 1, phrases, generator=generator).expand(-1, frames, -1)
    rows = torch.rand(batch, frames, 1, generator=generator).expand(-1, -1, phrases)
    draw = torch.where(unit == 0, cells, torch.where(unit == 1, columns, rows))
    return kp * (draw >= share).float()


def losses(model, features, kp, mask, mean, std, generator):
    """The loss terms of one batch (features not normalised)."""
    device = features.device
    x = (features - mean) / std * mask[..., None]
    kp_in = masked_kp(kp.cpu(), mask.cpu(), generator).to(device)
    mu_m, logvar_m = model.motion_encoder(x, mask)
    mu_p, logvar_p = model.kp_encoder(kp_in, mask)
    z_m, z_p = sample(mu_m, logvar_m), sample(mu_p, logvar_p)
    memory = torch.stack((z_m, z_p))
    # Per sample: [z_m], [z_p] or [z_m, z_p], one each for both decoders.
    choice = torch.randint(0, 3, (x.shape[0],), generator=generator).to(device)
    given = torch.stack((choice != 1, choice != 0), 1)
    x_hat = model.motion_decoder(memory, given, mask)
    kp_hat = model.kp_decoder(memory, given, mask)
    valid = mask[..., None].float()
    frames = valid.sum()
    joints = joints_of_features(features)
    joints_hat = joints_of_features(x_hat * std + mean)
    terms = {
        "motion": (torch.abs(x_hat - x) * valid).sum() / (frames * x.shape[-1]),
        "kp": (torch.abs(kp_hat - kp) * valid).sum() / (frames * kp.shape[-1]),
        "joints": (torch.abs(joints_hat - joints) * valid[..., None]).sum() / (frames * joints.shape[-2] * 3),
        "kl": kl_to_prior(mu_m, logvar_m) + kl_to_prior(mu_p, logvar_p),
        "distribution": kl_between(mu_m, logvar_m, mu_p, logvar_p) + kl_between(mu_p, logvar_p, mu_m, logvar_m),
        "embedding": F.smooth_l1_loss(z_m, z_p),
    }
    return terms


def total(terms, args):
    return (terms["motion"] + terms["kp"] + terms["joints"] + args.kl * (terms["kl"] + terms["distribution"])
            + args.align * terms["embedding"])


def save_checkpoint(path, state):
    temporary = path + ".tmp"
    torch.save(state, temporary)
    os.replace(temporary, path)


def build(config, device):
    return JointSpace(51, KP_DIM, config["d_model"], config["nhead"], config["layers"], config["ff"],
                      config["dropout"]).to(device)


def main(argv=None):
    args = parse_arguments(argv)
    if args.threads:
        torch.set_num_threads(args.threads)
    device = torch.device("cuda" if args.device == "auto" and torch.cuda.is_available()
                          else ("cpu" if args.device == "auto" else args.device))
    keys = ("corpus", "out", "batch", "d_model", "nhead", "layers", "ff", "dropout", "lr", "weight_decay", "kl",
            "align", "min_frames", "max_frames", "seed")
    checkpoint = torch.load(args.resume, map_location="cpu") if args.resume else None
    config = checkpoint["config"] if checkpoint else {k: getattr(args, k) for k in keys}
    seed_everything(config["seed"])
    clips = Clips(config["corpus"], config["min_frames"], config["max_frames"])
    print(json.dumps({"corpus": config["corpus"], "sequences": len(clips.usable), "frames_15fps": clips.frames(),
                      "skeleton": clips.skeleton, "device": str(device), "threads": torch.get_num_threads(),
                      "config": config}), flush=True)
    model = build(config, device)
    optimiser = torch.optim.AdamW(model.parameters(), lr=config["lr"], weight_decay=config["weight_decay"])
    rng = np.random.default_rng(config["seed"])
    generator = torch.Generator().manual_seed(config["seed"])
    step, elapsed = 0, 0.0
    if checkpoint:
        model.load_state_dict(checkpoint["model"])
        optimiser.load_state_dict(checkpoint["optimiser"])
        mean, std = checkpoint["mean"], checkpoint["std"]
        rng.bit_generator.state = checkpoint["rng"]
        generator.set_state(checkpoint["generator"])
        torch.set_rng_state(checkpoint["torch_rng"])
        step, elapsed = checkpoint["step"], checkpoint["elapsed"]
    else:
        mean, std = normalisation(clips, np.random.default_rng(config["seed"] + 1), args.stats_windows)
    mean_d, std_d = mean.to(device), std.to(device)
    run_dir = os.path.dirname(args.resume) if args.resume else config["out"]
    os.makedirs(run_dir, exist_ok=True)
    checkpoint_path = os.path.join(run_dir, "checkpoint.pt")

    def state():
        return {"config": config, "model": model.state_dict(), "optimiser": optimiser.state_dict(), "mean": mean,
                "std": std, "rng": rng.bit_generator.state, "generator": generator.get_state(),
                "torch_rng": torch.get_rng_state(), "step": step, "elapsed": elapsed, "skeleton": clips.skeleton}

    started = time.monotonic()
    model.train()
    last = None
    while step < args.steps and not (args.minutes and (time.monotonic() - started) / 60 >= args.minutes):
        t0 = time.monotonic()
        features, kp, mask = clips.batch(clips.windows(rng, config["batch"]))
        terms = losses(model, features.to(device), kp.to(device), mask.to(device), mean_d, std_d, generator)
        loss = total(terms, config_args(config))
        if not torch.isfinite(loss):
            raise SystemExit(f"train_joint_space.py: step {step}: the loss is not finite ({loss.item()})")
        optimiser.zero_grad(set_to_none=True)
        loss.backward()
        optimiser.step()
        step += 1
        seconds = time.monotonic() - t0
        elapsed += seconds
        last = {"step": step, "loss": loss.item(), **{k: v.item() for k, v in terms.items()},
                "step_seconds": round(seconds, 3), "elapsed_minutes": round(elapsed / 60, 2)}
        if step % args.log_every == 0 or step == 1:
            print(json.dumps(last), flush=True)
        if step % args.checkpoint_every == 0:
            save_checkpoint(checkpoint_path, state())
    if args.steps > 0 or not checkpoint:
        save_checkpoint(checkpoint_path, state())
    if last:
        print(json.dumps({"final": last}), flush=True)
    if args.export:
        export(args.export, model, config, mean, std, clips.skeleton, step)
        print(json.dumps({"exported": args.export, "step": step}), flush=True)


def config_args(config):
    return argparse.Namespace(kl=config["kl"], align=config["align"])


if __name__ == "__main__":
    main()
