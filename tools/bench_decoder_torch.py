#!/usr/bin/python3
"""PyTorch's decoding throughput for the model bench/bench_decode.cpp times:
ACTOR's decoder (nn.TransformerDecoder of nn.TransformerDecoderLayer, d_model
256, 4 heads, ff 1024, 4 layers, gelu, finallayer to 263), 120 frames per
sequence, float32, eval mode, no autograd. GFLOP/s use bench_decode's count
(the work of the decoder with its cross-attention computed once per sequence),
so that the two figures compare.

Run (Debian's python3-torch; its OpenBLAS must not see the machine's
OPENBLAS_* overrides):
  env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE /usr/bin/python3 tools/bench_decoder_torch.py [--threads 2] [--batches 1,16,256]
"""

import argparse
import time

import torch
import torch.nn as nn

D, HEADS, FF, LAYERS, OUT = 256, 4, 1024, 4, 263


def flops_per_sequence(t):
    layer = 2 * t * D * 3 * D + 2 * 2 * t * t * D + 2 * t * D * D + 2 * 2 * t * D * FF + 2 * 2 * D * D
    return LAYERS * layer + 2 * t * D * OUT


def positional_encoding(frames):
    import math
    position = torch.arange(frames, dtype=torch.float).unsqueeze(1)
    div_term = torch.exp(torch.arange(0, D, 2).float() * (-math.log(10000.0) / D))
    pe = torch.zeros(frames, D)
    pe[:, 0::2] = torch.sin(position * div_term)
    pe[:, 1::2] = torch.cos(position * div_term)
    return pe[:, None, :]


def timed(run, seconds):
    """(calls, seconds they took) of run() called for at least `seconds` after one warm-up call."""
    run()
    runs, t0 = 0, time.perf_counter()
    while True:
        run()
        runs += 1
        elapsed = time.perf_counter() - t0
        if elapsed >= seconds:
            return runs, elapsed


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--batches", default="1,16,256")
    parser.add_argument("--frames", type=int, default=120)
    parser.add_argument("--seconds", type=float, default=2.0)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    layer = nn.TransformerDecoderLayer(D, HEADS, FF, dropout=0.0, activation="gelu")
    decoder = nn.TransformerDecoder(layer, LAYERS).eval()
    final = nn.Linear(D, OUT).eval()
    pe = positional_encoding(args.frames)
    print(f"PyTorch {torch.__version__}, d_model {D}, {HEADS} heads, ff {FF}, {LAYERS} layers, output {OUT}, "
          f"{args.frames} frames, {torch.get_num_threads()} threads")
    print(f"{'batch':>8} {'sequences/s':>12} {'GFLOP/s':>10} {'ms/batch':>10}")
    with torch.no_grad():
        for n in map(int, args.batches.split(",")):
            z = torch.randn(1, n, D)
            mask = torch.zeros(n, args.frames, dtype=torch.bool)  # no padding: all sequences full length
            queries = pe.expand(args.frames, n, D)
            run = lambda: final(decoder(tgt=queries, memory=z, tgt_key_padding_mask=mask))  # noqa: E731
            runs, elapsed = timed(run, args.seconds)
            rate = runs * n / elapsed
            print(f"{n:>8} {rate:>12.1f} {rate * flops_per_sequence(args.frames) / 1e9:>10.1f} "
                  f"{1e3 * elapsed / runs:>10.2f}")


if __name__ == "__main__":
    main()
