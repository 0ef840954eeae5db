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
  mld     an MLD Lightning checkpoint (ChenFengYe/motion-latent-diffusion,
          {"state_dict": ...}): keys under "vae." are MldVae; its decoder
          half is kept (decoder.input_blocks.*, decoder.middle_block.*,
          decoder.output_blocks.*, decoder.linear_blocks.*, decoder.norm.*,
          query_pos_decoder.pe, final_layer.*) and written with architecture
          mld; the encoder half (encoder.*, query_pos_encoder.*,
          skel_embedding.*, global_motion_token, dist_layer.*) and the other
          modules (denoiser, text encoder) are dropped. Only arch
          encoder_decoder (MLD's released configs) is supported; PE_TYPE mld
          (a learned table) and actor (a sinusoidal buffer) both store their
          query table as query_pos_decoder.pe.
  module  a state_dict already in the canonical names (seqTransDecoder.layers.*,
          finallayer.*, optional actionBiases; or MLD's decoder names).

Checkpoints are read without running code from them (tools/checkpoint_reader.py:
torch.load(weights_only=True) after an inert pass over the pickle): only
tensors and plain containers. A module saved whole (torch.save(model)) or a
file naming any other class is refused: save its state_dict() where you trust
it, or build the model in-process with --module PKG.MOD:FACTORY (FACTORY()
returns the nn.Module or its state_dict; it is your code, imported from the
current directory or PYTHONPATH) in place of the checkpoint.

Outputs are as kpe's: written to a temporary file beside OUTPUT and renamed
(nothing partial is left), never over the checkpoint (also through a link),
an existing OUTPUT only with --force. Errors are one line on stderr,
"export_decoder.py: FILE: problem", with exit status 1 (2 for bad arguments).

The tensors give the architecture, d_model, num_layers, dim_feedforward and
output_dim; the hyperparameters they cannot give are options: --nhead,
--activation, --norm-first, --layer-norm-eps, --output-kind
(kp | humanml3d | raw). MLD's released VAEs: --nhead 4 --activation gelu
(post-norm), --output-kind humanml3d on HumanML3D.

Examples:
  /usr/bin/python3 tools/export_decoder.py --source tmr motion_decoder.pt \\
      -o tmr_decoder.h5 --nhead 4 --activation gelu --output-kind humanml3d
  /usr/bin/python3 tools/export_decoder.py --source mld vae_humanml3d.ckpt \\
      -o mld_decoder.h5 --nhead 4 --activation gelu --output-kind humanml3d

--self-test builds an ACTOR-structured and an MLD-structured module, saves
them in every source form, exports each and checks that the files hold the
modules' decoder tensors (exit 0), or exits 77 when h5py or torch is missing.
"""

import argparse
import importlib
import os
import re
import signal
import sys
import tempfile

from checkpoint_reader import CheckpointError, first_line, load_tensors, shown, state_dict_of

PROGRAM = "export_decoder.py"

COMPUTED_BUFFERS = re.compile(r"(^|\.)(sequence_pos_encoder|sequence_pos_encoding)\.pe$")
LAYER_KEY = re.compile(r"^seqTransDecoder\.layers\.(\d+)\.")
MLD_DECODER_KEY = re.compile(r"^(decoder\.|query_pos_decoder\.pe$|final_layer\.)")
MLD_INPUT_BLOCK_KEY = re.compile(r"^decoder\.input_blocks\.(\d+)\.")


def canonical_tensors(state, source):
    """The decoder's tensors of `state` (a state_dict) under canonical names."""
    out = {}
    for key, value in state.items():
        if source == "actor":
            if not key.startswith("decoder."):
                continue
            key = key[len("decoder."):]
        if source == "mld":
            if not key.startswith("vae."):
                continue
            key = key[len("vae."):]
            if not MLD_DECODER_KEY.match(key):
                continue
        if COMPUTED_BUFFERS.search(key):
            continue
        if source == "tmr" and key.startswith("final_layer."):
            key = "finallayer." + key[len("final_layer."):]
        if not value.is_floating_point():
            raise CheckpointError(f"{shown(key)} is a {value.dtype} tensor, not a floating-point weight")
        out[key] = value.detach().to("cpu").float().numpy()
    if is_mld(out):
        if "decoder.middle_block.multihead_attn.in_proj_weight" not in out:
            raise CheckpointError(f"the {source} source is MLD's arch all_encoder (no cross-attention); "
                                  "only arch encoder_decoder is supported")
    elif "finallayer.weight" not in out:
        raise CheckpointError(f"no finallayer (or final_layer) weight in the {source} source"
                              + (" (is --source right?)" if source == "module" else ""))
    return out


def is_mld(tensors):
    return "decoder.middle_block.linear1.weight" in tensors


def matrix(tensors, name):
    """The 2-D weight `name` of `tensors`; CheckpointError when it is absent or not 2-D."""
    if name not in tensors:
        raise CheckpointError(f"no {name} in the source")
    if tensors[name].ndim != 2:
        raise CheckpointError(f"{name} has shape {list(tensors[name].shape)}, not [rows, columns]")
    return tensors[name]


def hyperparameters(tensors, nhead, activation, norm_first, layer_norm_eps, output):
    if is_mld(tensors):
        blocks = {int(m.group(1)) for m in map(MLD_INPUT_BLOCK_KEY.match, tensors) if m}
        architecture, num_layers, final = "mld", 2 * len(blocks) + 1, "final_layer.weight"
        ff = matrix(tensors, "decoder.middle_block.linear1.weight").shape[0]
    else:
        layers = {int(m.group(1)) for m in map(LAYER_KEY.match, tensors) if m}
        architecture, num_layers, final = "actor", len(layers), "finallayer.weight"
        ff = matrix(tensors, "seqTransDecoder.layers.0.linear1.weight").shape[0]
    matrix(tensors, final)
    return {
        "architecture": architecture,
        "d_model": tensors[final].shape[1],
        "nhead": nhead,
        "num_layers": num_layers,
        "dim_feedforward": ff,
        "output_dim": tensors[final].shape[0],
        "activation": activation,
        "norm_first": int(norm_first),
        "layer_norm_eps": float(layer_norm_eps),
        "output": output,
    }


def write_decoder_group(h5file, tensors, attrs, compress=False, name="decoder"):
    """Writes /decoder (or the group `name`: any network's tensors and
    attributes) into an open h5py File. `compress`: shuffle + gzip (the small
    committed fixtures use it; readers decode it transparently)."""
    import numpy as np
    group = h5file.create_group(name)
    for name, value in sorted(tensors.items()):
        options = {"compression": "gzip", "compression_opts": 9, "shuffle": True} if compress and value.size > 64 else {}
        group.create_dataset(name, data=np.ascontiguousarray(value, dtype=np.float32), **options)
    for key, value in attrs.items():
        group.attrs[key] = value


class OutputError(Exception):
    """The output cannot be written: one line (without the file name)."""


def module_state(spec):
    """The state_dict of the module FACTORY() builds, for --module PKG.MOD:FACTORY."""
    import torch
    module_name, _, attribute = spec.partition(":")
    if not module_name or not attribute:
        raise CheckpointError("not PKG.MOD:FACTORY (a module to import and a callable in it)")
    sys.path.insert(0, os.getcwd())
    try:
        target = importlib.import_module(module_name)
        for part in attribute.split("."):
            target = getattr(target, part)
        built = target()
    except Exception as e:
        raise CheckpointError(f"{type(e).__name__}: {first_line(e)}") from None
    finally:
        sys.path.remove(os.getcwd())
    if isinstance(built, torch.nn.Module):
        return built.state_dict()
    return state_dict_of(built, f"{attribute}()")


def check_output(output_path, checkpoint, force):
    """OutputError unless `output_path` may be written: never the checkpoint
    itself (also through a link), an existing file only with `force`."""
    # samefile compares device and inode: it sees through symbolic links, hard links and "dir/../".
    if checkpoint and os.path.exists(output_path) and os.path.exists(checkpoint) and os.path.samefile(output_path,
                                                                                                      checkpoint):
        raise OutputError(f"is the input {shown(checkpoint)}; the exporter never writes over its input")
    if os.path.lexists(output_path) and not force:
        raise OutputError("output exists (use --force to overwrite)")
    if os.path.isdir(output_path):
        raise OutputError("is a directory")


def write_output(output_path, tensors, attrs, force):
    """Writes the weights file to a temporary file beside `output_path` and
    renames it there: an existing file is replaced only with `force` (and
    without it one created meanwhile is kept: the temporary file is linked,
    which fails on an existing name); nothing is left on failure."""
    import h5py
    directory, name = os.path.split(os.path.abspath(output_path))
    try:
        fd, temporary = tempfile.mkstemp(prefix=f".{name}.export-tmp-", dir=directory)
    except OSError as e:
        raise OutputError(f"cannot write in {shown(directory)}: {e.strerror}") from None
    os.close(fd)
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)  # mkstemp's 0600 is for the name's sake, not the output's
        with h5py.File(temporary, "w") as f:
            write_decoder_group(f, tensors, attrs)
        if force:
            os.replace(temporary, output_path)
        else:
            os.link(temporary, output_path)
    except FileExistsError:
        raise OutputError("output exists (use --force to overwrite)") from None
    except OSError as e:
        raise OutputError(f"cannot write: {shown(e.strerror) if e.strerror else first_line(e)}") from None
    finally:
        if os.path.lexists(temporary):
            os.unlink(temporary)


def export(path, source, output_path, nhead, activation, norm_first, eps, output, force=False, module=None):
    """Exports the checkpoint at `path` (or, with `module`, the model its
    factory builds) to `output_path`. CheckpointError names a problem of the
    input, OutputError one of the output."""
    check_output(output_path, path, force)
    state = module_state(module) if module else load_tensors(path)
    tensors = canonical_tensors(state, source)
    attrs = hyperparameters(tensors, nhead, activation, norm_first, eps, output)
    write_output(output_path, tensors, attrs, force)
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


class MldStyleVae:
    """Builds a module with MldVae's state_dict names (encoder_decoder, learned
    query positions) from torch modules, for the self-test: MLD's
    TransformerDecoderLayer has the parameter names of torch's."""

    @staticmethod
    def build(d_model, nhead, num_layers, dim_feedforward, output_dim, max_len=500):
        import torch
        import torch.nn as nn
        blocks = (num_layers - 1) // 2

        def layers(n):
            return nn.ModuleList(nn.TransformerDecoderLayer(d_model, nhead, dim_feedforward, dropout=0.0)
                                 for _ in range(n))
        module = nn.Module()
        module.decoder = nn.Module()
        module.decoder.input_blocks = layers(blocks)
        module.decoder.middle_block = layers(1)[0]
        module.decoder.output_blocks = layers(blocks)
        module.decoder.linear_blocks = nn.ModuleList(nn.Linear(2 * d_model, d_model) for _ in range(blocks))
        module.decoder.norm = nn.LayerNorm(d_model)
        module.query_pos_decoder = nn.Module()
        module.query_pos_decoder.pe = nn.Parameter(torch.rand(max_len, 1, d_model))
        module.final_layer = nn.Linear(d_model, output_dim)
        # Parts of the VAE the decoder does not use (the exporter drops them).
        module.encoder = layers(1)
        module.skel_embedding = nn.Linear(output_dim, d_model)
        module.global_motion_token = nn.Parameter(torch.randn(2, d_model))
        return module.eval()


def check_export(label, path, reference, expected_attrs):
    """1 (with a message) unless the file at `path` holds exactly the tensors
    `reference` and the attributes `expected_attrs`."""
    import h5py
    import numpy as np
    with h5py.File(path, "r") as f:
        group = f["decoder"]
        names = set(group.keys())
        if names != set(reference):
            print(f"self-test {label}: names {sorted(names ^ set(reference))} differ", file=sys.stderr)
            return 1
        for name, value in reference.items():
            if not np.array_equal(group[name][()], value):
                print(f"self-test {label}: {name} differs", file=sys.stderr)
                return 1
        attrs = dict(group.attrs)
        for key, value in expected_attrs.items():
            if attrs[key] != value:
                print(f"self-test {label}: attribute {key} is {attrs[key]}, not {value}", file=sys.stderr)
                return 1
    return 0


def self_test():
    try:
        import h5py  # noqa: F401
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
        sources = {"actor": actor, "tmr": tmr, "module": module.state_dict()}
        for source, obj in sources.items():
            src = os.path.join(tmp, source + ".pt")
            dst = os.path.join(tmp, source + ".h5")
            torch.save(obj, src)
            export(src, source, dst, 2, "gelu", False, 1e-5, "raw")
            expected = {"architecture": "actor", "d_model": 16, "nhead": 2, "num_layers": 2, "dim_feedforward": 32,
                        "output_dim": 5}
            if check_export(source, dst, reference, expected):
                return 1
        vae = MldStyleVae.build(16, 2, 5, 24, 7)
        decoder_part = {k: v.detach().numpy() for k, v in vae.state_dict().items() if MLD_DECODER_KEY.match(k)}
        lightning = {"state_dict": dict({"vae." + k: v for k, v in vae.state_dict().items()},
                                        **{"denoiser.proj.weight": torch.zeros(3, 3)}), "epoch": 1}
        decoder_only = torch.nn.Module()
        decoder_only.decoder, decoder_only.query_pos_decoder = vae.decoder, vae.query_pos_decoder
        decoder_only.final_layer = vae.final_layer
        expected = {"architecture": "mld", "d_model": 16, "nhead": 2, "num_layers": 5, "dim_feedforward": 24,
                    "output_dim": 7}
        for source, obj in {"mld": lightning, "module": decoder_only.state_dict()}.items():
            src = os.path.join(tmp, "mld_" + source + ".ckpt")
            dst = os.path.join(tmp, "mld_" + source + ".h5")
            torch.save(obj, src)
            export(src, source, dst, 2, "gelu", False, 1e-5, "raw")
            if check_export("mld " + source, dst, decoder_part, expected):
                return 1
    print("export_decoder self-test: actor, tmr, mld and module sources exported exactly")
    return 0


class OneLineParser(argparse.ArgumentParser):
    def error(self, message):
        print(f"{PROGRAM}: {shown(message)} (--help)", file=sys.stderr)
        sys.exit(2)


def parse_arguments(argv):
    parser = OneLineParser(prog=PROGRAM, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("checkpoint", nargs="?", help="the .pt / .ckpt / .tar file (a zip archive of torch.save)")
    parser.add_argument("-o", "--output", help="weights .h5 to write")
    parser.add_argument("-f", "--force", action="store_true", help="overwrite an existing output")
    parser.add_argument("--module", metavar="PKG.MOD:FACTORY",
                        help="export the nn.Module (or state_dict) FACTORY() returns, instead of a checkpoint")
    parser.add_argument("--source", choices=["actor", "tmr", "mld", "module"], default="module")
    parser.add_argument("--nhead", type=int, default=4, help="attention heads (default 4, as ACTOR and TMR)")
    parser.add_argument("--activation", choices=["gelu", "relu"], default="gelu")
    parser.add_argument("--norm-first", action="store_true", help="pre-norm layers (norm_first=True)")
    parser.add_argument("--layer-norm-eps", type=float, default=1e-5)
    parser.add_argument("--output-kind", dest="output_kind", choices=["kp", "humanml3d", "raw"], default="raw",
                        help="what the output rows are (attribute `output`)")
    parser.add_argument("--self-test", action="store_true", help="export a module built here in every source form")
    args = parser.parse_args(argv)
    if not args.self_test:
        if bool(args.checkpoint) == bool(args.module):
            parser.error("one checkpoint or --module PKG.MOD:FACTORY is required")
        if not args.output:
            parser.error("-o OUTPUT is required")
    return args


def stop_on_signal(number, frame):
    # SystemExit unwinds through write_output's cleanup of its temporary file.
    sys.exit(128 + number)


def main(argv=None):
    args = parse_arguments(argv)
    if args.self_test:
        return self_test()
    for number in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(number, stop_on_signal)
    try:
        tensors, attrs = export(args.checkpoint, args.source, args.output, args.nhead, args.activation,
                                args.norm_first, args.layer_norm_eps, args.output_kind, args.force, args.module)
    except CheckpointError as e:
        print(f"{PROGRAM}: {shown(args.module or args.checkpoint)}: {e}", file=sys.stderr)
        return 1
    except OutputError as e:
        print(f"{PROGRAM}: {shown(args.output)}: {e}", file=sys.stderr)
        return 1
    except ImportError as e:
        if e.name not in ("torch", "h5py"):
            raise
        print(f"{PROGRAM}: needs torch and h5py ({e.name} is missing: apt-get install python3-torch python3-h5py)",
              file=sys.stderr)
        return 1
    except MemoryError:
        print(f"{PROGRAM}: {shown(args.module or args.checkpoint)}: out of memory", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    print(f"{shown(args.output)}: {len(tensors)} tensors, " + ", ".join(f"{k}={v}" for k, v in attrs.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
