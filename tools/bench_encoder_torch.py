#!/usr/bin/python3
"""PyTorch's encoding throughput for the model bench/bench_encode.cpp times:
TEMOS's ActorAgnosticEncoder (skel_embedding Linear(263 -> 256), mu and
logvar tokens before the frames, the sinusoidal encoding, nn.TransformerEncoder
of 4 nn.TransformerEncoderLayer, d_model 256, 4 heads, ff 1024, gelu, the
frames beyond each length masked), 120 frames per sequence, float32, eval
mode, no autograd. GFLOP/s use bench_encode's count, so the figures compare.

Run (Debian's python3-torch; its OpenBLAS must not see the machine's
OPENBLAS_* overrides):
  env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE /usr/bin/python3 tools/bench_encoder_torch.py [--threads 2] [--batches 1,16,256]
"""

import os
import sys

import torch
import torch.nn as nn

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
# The same transformer size, positional table and timing as the decoder's.
from bench_decoder_torch import D, FF, HEADS, LAYERS, bench_arguments, positional_encoding, print_timed_batch  # noqa: E402,E501

IN = 263


def flops_per_sequence(frames):
    t = frames + 2
    layer = 2 * t * D * 3 * D + 2 * 2 * t * t * D + 2 * t * D * D + 2 * 2 * t * D * FF
    return 2 * frames * IN * D + LAYERS * layer


def main():
    args = bench_arguments(__doc__)
    embedding = nn.Linear(IN, D).eval()
    mu_token, logvar_token = torch.randn(D), torch.randn(D)
    layer = nn.TransformerEncoderLayer(D, HEADS, FF, dropout=0.0, activation="gelu")
    encoder = nn.TransformerEncoder(layer, LAYERS).eval()
    pe = positional_encoding(args.frames + 2)
    print(f"PyTorch {torch.__version__}, d_model {D}, {HEADS} heads, ff {FF}, {LAYERS} layers, input {IN}, "
          f"{args.frames} frames, {torch.get_num_threads()} threads")
    print(f"{'batch':>8} {'sequences/s':>12} {'GFLOP/s':>10} {'ms/batch':>10}")
    with torch.no_grad():
        for n in map(int, args.batches.split(",")):
            features = torch.randn(n, args.frames, IN)
            # TEMOS's forward: embed, tokens first, positions, the masked encoder, the two token outputs.
            mask = torch.zeros(n, args.frames + 2, dtype=torch.bool)  # all sequences full length

            def run():
                x = embedding(features).permute(1, 0, 2)
                tokens = torch.stack((mu_token, logvar_token))[:, None, :].expand(2, n, D)
                xseq = torch.cat((tokens, x), 0) + pe
                final = encoder(xseq, src_key_padding_mask=mask)
                return final[0], final[1]

            print_timed_batch(n, run, args.seconds, flops_per_sequence(args.frames))


if __name__ == "__main__":
    main()
