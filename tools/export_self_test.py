"""export_model.py --self-test, and the modules it builds: an ACTOR-structured
decoder and an MLD-structured VAE in every source form (a state_dict, an
ACTOR checkpoint, TMR's names, an MLD Lightning checkpoint), each exported
and compared with the module's tensors. The builders are also the decoder
fixtures' modules (make_decoder_fixtures.py) and the pytest's.
"""

import os
import sys
import tempfile

from model_sources import MLD_DECODER_KEY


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
    from export_model import Options, export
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
            export(src, source, dst, Options(2, "gelu", False, 1e-5, "raw"))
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
            export(src, source, dst, Options(2, "gelu", False, 1e-5, "raw"))
            if check_export("mld " + source, dst, decoder_part, expected):
                return 1
    print("export_model self-test: actor, tmr, mld and module sources exported exactly")
    return 0
