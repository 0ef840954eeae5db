#!/usr/bin/python3
"""Writes a kpe decoder weights file (HDF5 group /decoder) from a PyTorch
decoder: one float32 dataset per tensor under its canonical state_dict name,
and the hyperparameters as attributes.

Sources (--source):
  actor   an ACTOR checkpoint (Mathux/ACTOR, torch.save(model.state_dict())):
          keys under "decoder." are the decoder (Decoder_TRANSFORMER); its
          actionBiases make the model class-conditional; the computed buffer
          sequence_pos_encoder.pe is dropped.
  tmr     TMR's motion_decoder.pt (Mathux/TMR, the state_dict of
          ACTORStyleDecoder): final_layer.* becomes finallayer.*.
  module  a plain nn.Module saved whole with torch.save(module), or a
          state_dict, already in the canonical names (seqTransDecoder.layers.*,
          finallayer.*, optional actionBiases).

The tensors give d_model, num_layers, dim_feedforward and output_dim; the
hyperparameters they cannot give are options: --nhead, --activation,
--norm-first, --layer-norm-eps, --output-kind (kp | humanml3d | raw).

Example:
  /usr/bin/python3 tools/export_decoder.py --source tmr motion_decoder.pt \\
      -o tmr_decoder.h5 --nhead 4 --activation gelu --output-kind humanml3d

--self-test builds an ACTOR-structured module, saves it in every source form,
exports each and checks that the files hold the module's tensors (exit 0), or
exits 77 when h5py or torch is missing.
"""

import argparse
import os
import re
import sys
import tempfile

COMPUTED_BUFFERS = re.compile(r"(^|\.)(sequence_pos_encoder|sequence_pos_encoding)\.pe$")
LAYER_KEY = re.compile(r"^seqTransDecoder\.layers\.(\d+)\.")


def canonical_tensors(state, source):
    """The decoder's tensors of `state` (a state_dict) under canonical names."""
    out = {}
    for key, value in state.items():
        if source == "actor":
            if not key.startswith("decoder."):
                continue
            key = key[len("decoder."):]
        if COMPUTED_BUFFERS.search(key):
            continue
        if source == "tmr" and key.startswith("final_layer."):
            key = "finallayer." + key[len("final_layer."):]
        out[key] = value.detach().to("cpu").float().numpy()
    if "finallayer.weight" not in out:
        raise SystemExit(f"export_decoder: no finallayer (or final_layer) weight in the {source} source")
    return out


def hyperparameters(tensors, nhead, activation, norm_first, layer_norm_eps, output):
    layers = {int(m.group(1)) for m in map(LAYER_KEY.match, tensors) if m}
    d_model = tensors["finallayer.weight"].shape[1]
    return {
        "architecture": "actor",
        "d_model": d_model,
        "nhead": nhead,
        "num_layers": len(layers),
        "dim_feedforward": tensors["seqTransDecoder.layers.0.linear1.weight"].shape[0],
        "output_dim": tensors["finallayer.weight"].shape[0],
        "activation": activation,
        "norm_first": int(norm_first),
        "layer_norm_eps": float(layer_norm_eps),
        "output": output,
    }


def write_decoder_group(h5file, tensors, attrs, compress=False):
    """Writes /decoder into an open h5py File. `compress`: shuffle + gzip
    (the small committed fixtures use it; readers decode it transparently)."""
    import numpy as np
    group = h5file.create_group("decoder")
    for name, value in sorted(tensors.items()):
        options = {"compression": "gzip", "compression_opts": 9, "shuffle": True} if compress and value.size > 64 else {}
        group.create_dataset(name, data=np.ascontiguousarray(value, dtype=np.float32), **options)
    for key, value in attrs.items():
        group.attrs[key] = value


def load_state(path, source):
    import torch
    obj = torch.load(path, map_location="cpu")
    if isinstance(obj, torch.nn.Module):
        return obj.state_dict()
    if isinstance(obj, dict) and "state_dict" in obj and isinstance(obj["state_dict"], dict):
        return obj["state_dict"]
    return obj


def export(path, source, output_path, nhead, activation, norm_first, eps, output):
    import h5py
    tensors = canonical_tensors(load_state(path, source), source)
    attrs = hyperparameters(tensors, nhead, activation, norm_first, eps, output)
    with h5py.File(output_path, "w") as f:
        write_decoder_group(f, tensors, attrs)
    return tensors, attrs


class ActorStyleDecoder:
    """Builds ACTOR's decoder structure from torch modules (the names its
    checkpoints carry), for the self-test and the fixtures."""

    @staticmethod
    def build(d_model, nhead, num_layers, dim_feedforward, output_dim, activation, norm_first, eps, num_classes):
        import torch.nn as nn
        import torch
        module = nn.Module()
        layer = nn.TransformerDecoderLayer(d_model, nhead, dim_feedforward, dropout=0.0, activation=activation,
                                           layer_norm_eps=eps, norm_first=norm_first)
        module.seqTransDecoder = nn.TransformerDecoder(layer, num_layers)
        module.finallayer = nn.Linear(d_model, output_dim)
        if num_classes:
            module.actionBiases = nn.Parameter(torch.randn(num_classes, d_model))
        return module.eval()


def self_test():
    try:
        import h5py  # noqa: F401
        import numpy as np
        import torch
    except ImportError:
        return 77
    torch.manual_seed(0)
    module = ActorStyleDecoder.build(16, 2, 2, 32, 5, "gelu", False, 1e-5, 3)
    state = module.state_dict()
    reference = {k: v.numpy() for k, v in state.items()}
    with tempfile.TemporaryDirectory() as tmp:
        actor = dict({"decoder." + k: v for k, v in state.items()})
        actor["decoder.sequence_pos_encoder.pe"] = torch.zeros(5000, 1, 16)
        actor["encoder.muQuery"] = torch.zeros(3, 16)
        tmr = {("final_layer." + k[len("finallayer."):] if k.startswith("finallayer.") else k): v
               for k, v in state.items()}
        sources = {"actor": actor, "tmr": tmr, "module": module}
        for source, obj in sources.items():
            src = os.path.join(tmp, source + ".pt")
            dst = os.path.join(tmp, source + ".h5")
            torch.save(obj, src)
            export(src, source, dst, 2, "gelu", False, 1e-5, "raw")
            with h5py.File(dst, "r") as f:
                group = f["decoder"]
                names = set(group.keys())
                if names != set(reference):
                    print(f"self-test {source}: names {sorted(names ^ set(reference))} differ", file=sys.stderr)
                    return 1
                for name, value in reference.items():
                    if not np.array_equal(group[name][()], value):
                        print(f"self-test {source}: {name} differs", file=sys.stderr)
                        return 1
                attrs = dict(group.attrs)
                expected = {"d_model": 16, "nhead": 2, "num_layers": 2, "dim_feedforward": 32, "output_dim": 5}
                for key, value in expected.items():
                    if attrs[key] != value:
                        print(f"self-test {source}: attribute {key} is {attrs[key]}, not {value}", file=sys.stderr)
                        return 1
    print("export_decoder self-test: actor, tmr and module sources exported exactly")
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("checkpoint", nargs="?", help="the .pt / .ckpt / .tar file")
    parser.add_argument("-o", "--output", help="weights .h5 to write")
    parser.add_argument("--source", choices=["actor", "tmr", "module"], default="module")
    parser.add_argument("--nhead", type=int, default=4, help="attention heads (default 4, as ACTOR and TMR)")
    parser.add_argument("--activation", choices=["gelu", "relu"], default="gelu")
    parser.add_argument("--norm-first", action="store_true", help="pre-norm layers (norm_first=True)")
    parser.add_argument("--layer-norm-eps", type=float, default=1e-5)
    parser.add_argument("--output-kind", dest="output_kind", choices=["kp", "humanml3d", "raw"], default="raw",
                        help="what the output rows are (attribute `output`)")
    parser.add_argument("--self-test", action="store_true", help="export a module built here in every source form")
    args = parser.parse_args()
    if args.self_test:
        return self_test()
    if not args.checkpoint or not args.output:
        parser.error("a checkpoint and -o OUTPUT are required")
    tensors, attrs = export(args.checkpoint, args.source, args.output, args.nhead, args.activation, args.norm_first,
                            args.layer_norm_eps, args.output_kind)
    print(f"{args.output}: {len(tensors)} tensors, " + ", ".join(f"{k}={v}" for k, v in attrs.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
