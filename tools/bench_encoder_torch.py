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

import argparse
import math
import time

import torch
import torch.nn as nn

D, HEADS, FF, LAYERS, IN = 256, 4, 1024, 4, 263


def flops_per_sequence(frames):
    t = frames + 2
    layer = 2 * t * D * 3 * D + 2 * 2 * t * t * D + 2 * t * D * D + 2 * 2 * t * D * FF
    return 2 * frames * IN * D + LAYERS * layer


def positional_encoding(tokens):
    position = torch.arange(tokens, dtype=torch.float).unsqueeze(1)
    div_term = torch.exp(torch.arange(0, D, 2).float() * (-math.log(10000.0) / D))
    pe = torch.zeros(tokens, D)
    pe[:, 0::2] = torch.sin(position * div_term)
    pe[:, 1::2] = torch.cos(position * div_term)
    return pe[:, None, :]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--batches", default="1,16,256")
    parser.add_argument("--frames", type=int, default=120)
    parser.add_argument("--seconds", type=float, default=2.0)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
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

            run()
            runs, t0 = 0, time.perf_counter()
            while True:
                run()
                runs += 1
                elapsed = time.perf_counter() - t0
                if elapsed >= args.seconds:
                    break
            rate = runs * n / elapsed
            print(f"{n:>8} {rate:>12.1f} {rate * flops_per_sequence(args.frames) / 1e9:>10.1f} "
                  f"{1e3 * elapsed / runs:>10.2f}")


if __name__ == "__main__":
    main()
