"""The reference projects' own forward passes, called as each project calls
them, on packed sequences: the encoder fixtures' references
(make_encoder_fixtures.py) and export_model.py --check run these. Each
takes the part's module (run in its own dtype: the fixtures run float64
copies) and returns what kpe computes, packed the way kpe writes it.

And what a module says of its hyperparameters (module_settings), which the
exporter reads instead of trusting options.
"""

import torch
import torch.nn.functional as F

from model_sources import part_prefix


def part_module(model, source, part):
    """The submodule of `model` holding `part` ("encoder" | "decoder") as
    `source` keeps it (model.motionencoder, model.vae, ...), or None."""
    prefix = part_prefix(model.state_dict(), source, part)
    if prefix is None:
        return None
    return model.get_submodule(prefix[:-1]) if prefix else model


def padded(x, offsets, dtype):
    """x [frames, input_dim] packed by offsets -> ([N, T, input_dim] zero-padded, mask [N, T], lengths)."""
    lengths = [int(offsets[i + 1] - offsets[i]) for i in range(len(offsets) - 1)]
    batch = torch.zeros(len(lengths), max(lengths), x.shape[1], dtype=dtype)
    for s, n in enumerate(lengths):
        batch[s, :n] = torch.as_tensor(x[offsets[s]:offsets[s + 1]], dtype=dtype)
    mask = torch.arange(max(lengths))[None, :] < torch.tensor(lengths)[:, None]
    return batch, mask, lengths


def dtype_of(module):
    return next(module.parameters()).dtype


def log_variance(normal):
    # The distribution keeps std = exp(logvar) ** 0.5; kpe gives logvar itself.
    return torch.log(normal.scale ** 2)


def run_encoder(module, source, x, offsets, labels=None):
    """(mu [N, d], logvar [N, d] or None) of the packed sequences by `module`'s own forward pass."""
    batch, mask, lengths = padded(x, offsets, dtype_of(module))
    with torch.no_grad():
        if source == "temos":  # ActorAgnosticEncoder.forward -> Normal(mu, std), or the embedding without a VAE
            out = module(batch, lengths)
            if isinstance(out, torch.distributions.Normal):
                return out.loc, log_variance(out)
            return out, None
        if source == "tmr":  # ACTORStyleEncoder.forward -> [N, tokens, d]
            out = module({"x": batch, "mask": mask})
            return out[:, 0], (out[:, 1] if out.shape[1] == 2 else None)
        if source == "actor":  # Encoder_TRANSFORMER.forward -> {"mu", "logvar"}; x [N, njoints, nfeats, T]
            n, frames, _ = batch.shape
            x4 = batch.reshape(n, frames, module.njoints, module.nfeats).permute(0, 2, 3, 1)
            out = module({"x": x4, "y": torch.as_tensor(labels, dtype=torch.int64), "mask": mask})
            return out["mu"], out["logvar"]
        if source == "mld":  # MldVae.encode -> (sample, Normal(mu, std)), mu [1, N, d]
            _, dist = module.encode(batch, lengths)
            return dist.loc[0], log_variance(dist)[0]
    raise ValueError(f"no forward pass known for the {source} source")


def run_decoder(module, source, z, lengths, y=None):
    """The valid frames [sum of lengths, output_dim] that `module`'s own
    forward pass decodes from z [N, d], sequence after sequence."""
    z = torch.as_tensor(z, dtype=dtype_of(module))
    mask = torch.arange(max(lengths))[None, :] < torch.tensor(lengths)[:, None]
    with torch.no_grad():
        if source == "temos":  # ActorAgnosticDecoder.forward -> [N, T, output]
            feats = module(z, lengths)
        elif source == "tmr":  # ACTORStyleDecoder.forward -> [N, T, output]
            feats = module({"z": z, "mask": mask})
        elif source == "actor":  # Decoder_TRANSFORMER.forward -> batch["output"] [N, njoints, nfeats, T]
            batch = {"z": z, "y": torch.as_tensor(y, dtype=torch.int64), "mask": mask,
                     "lengths": torch.tensor(lengths)}
            out = module(batch)["output"]
            feats = out.permute(0, 3, 1, 2).reshape(len(lengths), max(lengths), -1)
        elif source == "mld":  # MldVae.decode(z [1, N, d]) -> [N, T, output]
            feats = module.decode(z[None], lengths)
        else:
            raise ValueError(f"no forward pass known for the {source} source")
    return torch.cat([feats[s, :n] for s, n in enumerate(lengths)], 0)


def activation_name(function):
    """"gelu" | "relu" for a layer's activation (a function or a module), else its name."""
    if function is F.gelu or (isinstance(function, torch.nn.GELU) and function.approximate == "none"):
        return "gelu"
    if function is F.relu or isinstance(function, torch.nn.ReLU):
        return "relu"
    return getattr(function, "__name__", type(function).__name__)


def module_settings(module):
    """What `module`'s transformer layers say: {"nhead", "activation",
    "norm_first", "layer_norm_eps"} as far as it carries them (from
    nn.MultiheadAttention.num_heads and the first layer with linear1 and
    norm1: its activation, norm_first or MLD's normalize_before, norm1.eps)."""
    settings = {}
    for sub in module.modules():
        if "nhead" not in settings and isinstance(sub, torch.nn.MultiheadAttention):
            settings["nhead"] = sub.num_heads
        if "activation" not in settings and hasattr(sub, "linear1") and hasattr(sub, "norm1"):
            if hasattr(sub, "activation"):
                settings["activation"] = activation_name(sub.activation)
            for flag in ("norm_first", "normalize_before"):
                if isinstance(getattr(sub, flag, None), bool):
                    settings["norm_first"] = getattr(sub, flag)
            if isinstance(sub.norm1, torch.nn.LayerNorm):
                settings["layer_norm_eps"] = sub.norm1.eps
    return settings
