#!/usr/bin/python3
"""PyTorch's encoding throughput for the encoder target of issue 19: TEMOS's
ActorAgnosticEncoder structure (skel_embedding 263 -> 256, mu and logvar
tokens before the frames, the sinusoidal table, nn.TransformerEncoder of 4
nn.TransformerEncoderLayer, d_model 256, 4 heads, ff 1024, gelu, post-norm),
120 frames per sequence, batch 256, float32, eval mode, no autograd, a key
padding mask as the encoder takes it (every sequence full length).
--batch-first builds the layers as TMR's ACTORStyleEncoder does
(batch_first=True), which lets PyTorch 1.13 take its fused inference path.
Prints one line of JSON: sequences/s, ms per batch and GFLOP/s (the work
of the embedding and the layers over frames + 2 tokens).

Run (Debian's python3-torch; its OpenBLAS must not see the machine's
OPENBLAS_* overrides):
  env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE /usr/bin/python3 tools/bench_encoder_torch.py [--threads 2]
"""

import argparse
import json

import torch
import torch.nn as nn

from bench_decoder_torch import D, FF, HEADS, LAYERS, positional_encoding, timed  # the decoder bench's model sizes

INPUT = 263


def flops_per_sequence(frames):
    t = frames + 2
    layer = 2 * t * D * 3 * D + 2 * 2 * t * t * D + 2 * t * D * D + 2 * 2 * t * D * FF
    return 2 * frames * INPUT * D + LAYERS * layer


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--batch", type=int, default=256)
    parser.add_argument("--frames", type=int, default=120)
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--batch-first", action="store_true", help="TMR's layout (PyTorch's fused path)")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    embedding = nn.Linear(INPUT, D).eval()
    tokens = torch.randn(2, D)
    layer = nn.TransformerEncoderLayer(D, HEADS, FF, dropout=0.1, activation="gelu", batch_first=args.batch_first)
    encoder = nn.TransformerEncoder(layer, LAYERS).eval()
    n, frames = args.batch, args.frames
    pe = positional_encoding(frames + 2)[:, 0]  # [tokens + frames, D]
    x = torch.randn(n, frames, INPUT)
    mask = torch.zeros(n, frames + 2, dtype=torch.bool)  # True would be padding: every sequence is full length

    def run():
        embedded = embedding(x)  # [N, T, D]
        sequence = torch.cat([tokens[None].expand(n, 2, D), embedded], 1) + pe[None]
        if args.batch_first:
            return encoder(sequence, src_key_padding_mask=mask)[:, :2]
        return encoder(sequence.transpose(0, 1), src_key_padding_mask=mask)[:2]

    with torch.no_grad():
        runs, elapsed = timed(run, args.seconds)
    rate = runs * n / elapsed
    print(json.dumps({
        "bench": "encoder_torch", "torch": torch.__version__, "layout": "batch_first" if args.batch_first else "temos",
        "d_model": D, "nhead": HEADS, "dim_feedforward": FF, "num_layers": LAYERS, "input_dim": INPUT,
        "frames": frames, "batch": n, "threads": torch.get_num_threads(), "runs": runs,
        "sequences_per_s": round(rate, 2), "ms_per_batch": round(1e3 * elapsed / runs, 2),
        "gflop_per_s": round(rate * flops_per_sequence(frames) / 1e9, 2)}))


if __name__ == "__main__":
    main()
