#!/usr/bin/python3
"""Writes a kpe weights file from PyTorch: the HDF5 group /encoder (a motion
or KP encoder), /decoder (a decoder), or both (a whole VAE), each one
float32 dataset per tensor under its canonical state_dict name and the
hyperparameters as attributes (docs/decoder.md, docs/file-layouts.md).

Sources (--source), each read for an encoder and a decoder (model_sources.py):
  temos   a TEMOS Lightning checkpoint (Mathux/TEMOS; "motionencoder." is
          ActorAgnosticEncoder, "motiondecoder." ActorAgnosticDecoder; the
          text encoder is not taken) or either module's own state_dict.
  tmr     TMR's motion_encoder.pt / motion_decoder.pt (Mathux/TMR,
          ACTORStyleEncoder / ACTORStyleDecoder), or a checkpoint holding
          them as "motion_encoder." / "motion_decoder.": projection becomes
          skel_embedding, tokens [2, d] mu_token and logvar_token ([1, d],
          not a VAE: mu_token only), final_layer finallayer.
  actor   an ACTOR checkpoint (Mathux/ACTOR, torch.save(model.state_dict())):
          "encoder." (Encoder_TRANSFORMER: skelEmbedding, muQuery and
          sigmaQuery [C, d] become skel_embedding, mu_token, logvar_token)
          and "decoder." (Decoder_TRANSFORMER; actionBiases make it
          class-conditional).
  mld     an MLD Lightning checkpoint (ChenFengYe/motion-latent-diffusion,
          {"state_dict": ...}; keys under "vae." are MldVae) or MldVae's own
          state_dict: the encoder half (skel_embedding, global_motion_token,
          query_pos_encoder.pe, encoder.*) and the decoder half
          (decoder.*, query_pos_decoder.pe, final_layer.*) under MldVae's
          names, architecture mld; the denoiser and text encoder are dropped.
          Only arch encoder_decoder with latent_size 1 and no MLP_DIST (MLD's
          released configs) is supported.
  module  a state_dict already in the canonical names.
Computed positional buffers (sequence_pos_encoding.pe) are dropped: kpe
computes them. Several checkpoints may be given (TMR's encoder and decoder
files make one VAE file); a tensor in two of them is refused.

Checkpoints are read without running code from them (tools/checkpoint_reader.py:
torch.load(weights_only=True) after an inert pass over the pickle): only
tensors and plain containers. A module saved whole (torch.save(model)) or a
file naming any other class is refused: save its state_dict() where you trust
it, or build the model in-process with --module PKG.MOD:FACTORY (FACTORY()
returns the nn.Module or its state_dict; it is your code, imported from the
current directory or PYTHONPATH) in place of the checkpoint.

Hyperparameters: the tensors give the architecture, d_model, num_layers,
dim_feedforward, input_dim and output_dim. An nn.Module (--module) gives
nhead (nn.MultiheadAttention.num_heads), activation, norm_first and
layer_norm_eps (its layers'); an option contradicting the module is refused.
Otherwise they are the options --nhead (default 4), --activation (gelu),
--norm-first, --layer-norm-eps (1e-5), --input-kind / --output-kind
(kp | humanml3d | raw; one given is the other's default). MLD's released
VAEs: --nhead 4 --activation gelu (post-norm), --output-kind humanml3d on
HumanML3D.

--check (with --module and a project source) runs the module's own forward
pass (the encoder's mu and logvar, the decoder's output) on random inputs
and `kpe encode` / `kpe decode --device cpu` (the kpe of --kpe PATH, default
kpe on PATH) on the written file, and exits 1 unless they agree within 1e-4;
the file is then not written.

Outputs are as kpe's: written to a temporary file beside OUTPUT and renamed
(nothing partial is left), never over a checkpoint (also through a link),
an existing OUTPUT only with --force. Errors are one line on stderr,
"export_model.py: FILE: problem", with exit status 1 (2 for bad arguments).

Examples:
  /usr/bin/python3 tools/export_model.py --source tmr motion_encoder.pt motion_decoder.pt \\
      -o tmr_vae.h5 --nhead 4 --activation gelu --input-kind humanml3d
  /usr/bin/python3 tools/export_model.py --source mld vae_humanml3d.ckpt \\
      -o mld_vae.h5 --nhead 4 --activation gelu --output-kind humanml3d
  /usr/bin/python3 tools/export_model.py --source temos --module my_temos:build -o temos.h5 --check

--self-test builds an ACTOR-structured and an MLD-structured module, saves
them in every source form, exports each and checks that the files hold the
modules' decoder tensors (exit 0), or exits 77 when h5py or torch is missing.
"""

import argparse
import importlib
import os
import signal
import sys
from dataclasses import dataclass
from typing import Optional

from checkpoint_reader import CheckpointError, first_line, load_tensors, shown, state_dict_of
from export_output import OutputError, check_output, write_output
from model_sources import SOURCES, decoder_tensors, encoder_hyperparameters, encoder_tensors, hyperparameters

PROGRAM = "export_model.py"


@dataclass
class Options:
    """The hyperparameter options; None: not given."""
    nhead: Optional[int] = None
    activation: Optional[str] = None
    norm_first: Optional[bool] = None
    layer_norm_eps: Optional[float] = None
    output_kind: Optional[str] = None
    input_kind: Optional[str] = None


DEFAULTS = {"nhead": 4, "activation": "gelu", "norm_first": False, "layer_norm_eps": 1e-5}
FLAGS = {"nhead": "--nhead", "activation": "--activation", "norm_first": "--norm-first",
         "layer_norm_eps": "--layer-norm-eps"}
WHERE = {"nhead": "nn.MultiheadAttention.num_heads", "activation": "its layers' activation",
         "norm_first": "its layers' norm_first", "layer_norm_eps": "its layers' norm1.eps"}


def settings(options, part):
    """nhead, activation, norm_first, layer_norm_eps of a part: its module's
    (`part`, or None for a checkpoint) where it has them, else the options,
    else the defaults. CheckpointError for an option that contradicts the module."""
    from reference_runs import module_settings
    found = module_settings(part) if part is not None else {}
    resolved = {}
    for key, default in DEFAULTS.items():
        given = getattr(options, key)
        if key not in found:
            resolved[key] = default if given is None else given
            continue
        if given is not None and given != found[key]:
            option = FLAGS[key] if key == "norm_first" else f"{FLAGS[key]} {given}"
            theirs = "post-norm layers" if key == "norm_first" else found[key]
            raise CheckpointError(f"{option} contradicts the module's {theirs} ({WHERE[key]}); leave {FLAGS[key]} out")
        resolved[key] = found[key]
    if resolved["activation"] not in ("gelu", "relu"):
        raise CheckpointError(f"the module's activation {shown(str(resolved['activation']))} is not supported "
                              "(gelu or relu)")
    return resolved


def loaded_module(spec):
    """What FACTORY() returns (an nn.Module or a state_dict), for --module PKG.MOD:FACTORY."""
    module_name, _, attribute = spec.partition(":")
    if not module_name or not attribute:
        raise CheckpointError("not PKG.MOD:FACTORY (a module to import and a callable in it)")
    sys.path.insert(0, os.getcwd())
    try:
        target = importlib.import_module(module_name)
        for part in attribute.split("."):
            target = getattr(target, part)
        return target()
    except Exception as e:
        if unpickling_failed(e):
            raise CheckpointError(f"{attribute}() loads a module saved whole (torch.save(model)) whose class cannot "
                                  f"be imported here ({type(e).__name__}: {first_line(e)}): save its state_dict() "
                                  "where the class is defined (torch.save(model.state_dict(), PATH)) and export "
                                  "that file, or make the class importable here (its module on PYTHONPATH; a class "
                                  "defined in a script's __main__ must move to a module)") from None
        raise CheckpointError(f"{type(e).__name__}: {first_line(e)}") from None
    finally:
        sys.path.remove(os.getcwd())


def unpickling_failed(error):
    """Whether `error` is torch.load failing to find a pickled class."""
    frames, tb = [], error.__traceback__
    while tb is not None:
        frames.append(tb.tb_frame.f_code.co_filename)
        tb = tb.tb_next
    return isinstance(error, (AttributeError, ModuleNotFoundError)) and any(
        f.replace("\\", "/").endswith(("torch/serialization.py", "torch/_weights_only_unpickler.py")) for f in frames)


def merged_state(paths):
    """The state_dicts of the checkpoints at `paths` as one; InputError naming the file at fault."""
    state, origin = {}, {}
    for path in paths:
        try:
            for key, value in load_tensors(path).items():
                if key in state:
                    raise CheckpointError(f"{shown(key)} is also in {shown(origin[key])}; give each tensor once")
                state[key], origin[key] = value, path
        except CheckpointError as e:
            raise InputError(path, e) from None
    return state


class InputError(Exception):
    """A CheckpointError of one input, with the input's name."""

    def __init__(self, name, error):
        super().__init__(str(error))
        self.name = name


def export(paths, source, output_path, options, force=False, module=None, check_with=None):
    """Exports the checkpoints at `paths` (a path or a list; or, with
    `module`, what its factory builds) to `output_path`; with `check_with`
    (the kpe binary), compares kpe with the module's forward pass first.
    Returns ({"encoder" / "decoder": (tensors, attributes)}, --check's
    (largest difference, where) or None). InputError names
    a problem of an input, OutputError one of the output."""
    import torch
    paths = [paths] if isinstance(paths, str) else list(paths or [])
    for path in paths:
        check_output(output_path, path, force)
    model = None
    if module:
        try:
            built = loaded_module(module)
            model = built if isinstance(built, torch.nn.Module) else None
            state = model.state_dict() if model is not None else state_dict_of(built, f"{module}()")
        except CheckpointError as e:
            raise InputError(module, e) from None
    else:
        state = merged_state(paths)
    name = module or paths[0]
    try:
        if check_with and model is None:
            raise CheckpointError("--check runs the model's own forward pass: give the model with --module "
                                  "PKG.MOD:FACTORY (an nn.Module)")
        if check_with and source == "module":
            raise CheckpointError("--check calls the project's forward pass: name it with --source temos, tmr, "
                                  "actor or mld")
        groups = model_groups(state, source, options, model)
    except CheckpointError as e:
        raise InputError(name, e) from None
    check, checked = None, []
    if check_with:
        from export_check import CheckError, compare_with_kpe

        def check(path):
            try:
                checked.append(compare_with_kpe(model, source, path, groups, check_with))
            except CheckError as e:
                raise InputError(name, f"--check: {e}") from None
    write_output(output_path, groups, force, check)
    return groups, (checked[0] if checked else None)


def model_groups(state, source, options, model):
    """{"encoder" / "decoder": (tensors, attributes)} of `state`."""
    from reference_runs import part_module
    groups = {}
    input_kind = options.input_kind or options.output_kind or "raw"
    output_kind = options.output_kind or options.input_kind or "raw"
    tensors, architecture = encoder_tensors(state, source)
    if tensors is not None:
        s = settings(options, part_module(model, source, "encoder") if model is not None else None)
        groups["encoder"] = (tensors, encoder_hyperparameters(tensors, architecture, s["nhead"], s["activation"],
                                                              s["norm_first"], s["layer_norm_eps"], input_kind))
    tensors = decoder_tensors(state, source)
    if tensors is not None:
        s = settings(options, part_module(model, source, "decoder") if model is not None else None)
        groups["decoder"] = (tensors, hyperparameters(tensors, s["nhead"], s["activation"], s["norm_first"],
                                                      s["layer_norm_eps"], output_kind))
    if not groups:
        raise CheckpointError(f"no encoder (seqTransEncoder.layers.*, MLD's encoder.*) or decoder "
                              f"(seqTransDecoder.*, finallayer.*, MLD's decoder.*) in the {source} source"
                              + (" (is --source right?)" if source == "module" else ""))
    return groups


class OneLineParser(argparse.ArgumentParser):
    def error(self, message):
        print(f"{PROGRAM}: {shown(message)} (--help)", file=sys.stderr)
        sys.exit(2)


def parse_arguments(argv):
    parser = OneLineParser(prog=PROGRAM, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("checkpoint", nargs="*", help="the .pt / .ckpt / .tar files (zip archives of torch.save)")
    parser.add_argument("-o", "--output", help="weights .h5 to write")
    parser.add_argument("-f", "--force", action="store_true", help="overwrite an existing output")
    parser.add_argument("--module", metavar="PKG.MOD:FACTORY",
                        help="export the nn.Module (or state_dict) FACTORY() returns, instead of a checkpoint")
    parser.add_argument("--source", choices=SOURCES, default="module")
    parser.add_argument("--nhead", type=int, help="attention heads (default 4, as ACTOR and TMR; a module's own)")
    parser.add_argument("--activation", choices=["gelu", "relu"], help="default gelu; a module's own")
    parser.add_argument("--norm-first", action="store_true", default=None,
                        help="pre-norm layers (norm_first=True); a module's own")
    parser.add_argument("--layer-norm-eps", type=float, help="default 1e-5; a module's own")
    parser.add_argument("--output-kind", dest="output_kind", choices=["kp", "humanml3d", "raw"],
                        help="what the decoder's output rows are (attribute `output`; default raw)")
    parser.add_argument("--input-kind", dest="input_kind", choices=["kp", "humanml3d", "raw"],
                        help="what the encoder's input rows are (attribute `input_kind`; default raw)")
    parser.add_argument("--check", action="store_true",
                        help="compare kpe on the CPU with the module's own forward pass (within 1e-4)")
    parser.add_argument("--kpe", default="kpe", metavar="PATH", help="the kpe binary --check runs (default: on PATH)")
    parser.add_argument("--self-test", action="store_true", help="export a module built here in every source form")
    args = parser.parse_args(argv)
    if not args.self_test:
        if bool(args.checkpoint) == bool(args.module):
            parser.error("one or more checkpoints or --module PKG.MOD:FACTORY is required")
        if not args.output:
            parser.error("-o OUTPUT is required")
    return args


def stop_on_signal(number, frame):
    # SystemExit unwinds through write_output's cleanup of its temporary file.
    sys.exit(128 + number)


def main(argv=None):
    args = parse_arguments(argv)
    if args.self_test:
        from export_self_test import self_test
        return self_test()
    for number in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(number, stop_on_signal)
    options = Options(args.nhead, args.activation, args.norm_first, args.layer_norm_eps, args.output_kind,
                      args.input_kind)
    named = args.module or (args.checkpoint[0] if args.checkpoint else "")
    try:
        groups, checked = export(args.checkpoint, args.source, args.output, options, args.force, args.module,
                        args.kpe if args.check else None)
    except InputError as e:
        print(f"{PROGRAM}: {shown(e.name)}: {e}", file=sys.stderr)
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
        print(f"{PROGRAM}: {shown(named)}: out of memory", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    for group, (tensors, attrs) in groups.items():
        print(f"{shown(args.output)}: /{group}: {len(tensors)} tensors, "
              + ", ".join(f"{k}={v}" for k, v in attrs.items()))
    if checked:
        print(f"{shown(args.output)}: --check: kpe on the CPU agrees with the module within 1e-4 "
              f"(largest difference {checked[0]:.2g}, {checked[1]})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
