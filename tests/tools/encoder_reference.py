"""The four encoders computed in float64 numpy from a weights file's
/encoder group alone (its canonical names and attributes, as
engine/encode/encoder_config.h describes each architecture), one sequence
at a time: a reference written apart from both PyTorch and kpe, so that a
fixture whose names, attributes or values do not say what its PyTorch class
computed fails against it."""

import math

import numpy as np


def layer_norm(x, weight, bias, eps):
    mean = x.mean(-1, keepdims=True)
    variance = ((x - mean) ** 2).mean(-1, keepdims=True)
    return (x - mean) / np.sqrt(variance + eps) * weight + bias


def activation(name, x):
    if name == "relu":
        return np.maximum(x, 0)
    erf = np.vectorize(math.erf)
    return 0.5 * x * (1 + erf(x / math.sqrt(2)))


def self_attention(x, t, prefix, nhead):
    d = x.shape[1]
    qkv = x @ t[prefix + "in_proj_weight"].T + t[prefix + "in_proj_bias"]
    heads = []
    size = d // nhead
    for h in range(nhead):
        q, k, v = (qkv[:, part * d + h * size: part * d + (h + 1) * size] for part in range(3))
        scores = q @ k.T / math.sqrt(size)
        scores = np.exp(scores - scores.max(-1, keepdims=True))
        heads.append(scores / scores.sum(-1, keepdims=True) @ v)
    return np.concatenate(heads, 1) @ t[prefix + "out_proj.weight"].T + t[prefix + "out_proj.bias"]


def encoder_layer(x, t, prefix, a):
    """torch.nn.TransformerEncoderLayer (and MLD's, which has its names)."""
    eps = float(a["layer_norm_eps"])

    def norm(y, which):
        return layer_norm(y, t[f"{prefix}{which}.weight"], t[f"{prefix}{which}.bias"], eps)

    def attend(y):
        return self_attention(y, t, prefix + "self_attn.", int(a["nhead"]))

    def feed_forward(y):
        hidden = activation(a["activation"], y @ t[prefix + "linear1.weight"].T + t[prefix + "linear1.bias"])
        return hidden @ t[prefix + "linear2.weight"].T + t[prefix + "linear2.bias"]
    if int(a["norm_first"]):
        x = x + attend(norm(x, "norm1"))
        return x + feed_forward(norm(x, "norm2"))
    x = norm(x + attend(x), "norm1")
    return norm(x + feed_forward(x), "norm2")


def sinusoidal(rows, d):
    """The positional table as TEMOS, TMR and ACTOR compute it: in float32
    (positions past a few hundred differ from a float64 table by ~1e-5)."""
    position = np.arange(rows, dtype=np.float32)[:, None]
    div = np.exp(np.arange(0, d, 2, dtype=np.float32) * np.float32(-math.log(10000.0) / d))
    table = np.zeros((rows, d), dtype=np.float32)
    table[:, 0::2] = np.sin(position * div)
    table[:, 1::2] = np.cos(position * div)
    return table.astype(np.float64)


def encode_one(t, a, x, label=None):
    """(mu [d], logvar [d] or None) of one sequence x [frames, input_dim]."""
    architecture = a["architecture"]
    embedded = x @ t["skel_embedding.weight"].T + t["skel_embedding.bias"]
    if architecture == "mld":
        tokens = t["global_motion_token"]
    elif architecture == "actor":
        tokens = np.stack([t["mu_token"][label], t["logvar_token"][label]])
    else:
        tokens = np.stack([t[n] for n in ("mu_token", "logvar_token") if n in t])
    sequence = np.concatenate([tokens, embedded], 0)
    if architecture == "mld":
        sequence = sequence + t["query_pos_encoder.pe"][:len(sequence), 0]
        blocks = (int(a["num_layers"]) - 1) // 2
        skips = []
        for i in range(blocks):
            sequence = encoder_layer(sequence, t, f"encoder.input_blocks.{i}.", a)
            skips.append(sequence)
        sequence = encoder_layer(sequence, t, "encoder.middle_block.", a)
        for j in range(blocks):
            joined = np.concatenate([sequence, skips.pop()], 1)
            sequence = joined @ t[f"encoder.linear_blocks.{j}.weight"].T + t[f"encoder.linear_blocks.{j}.bias"]
            sequence = encoder_layer(sequence, t, f"encoder.output_blocks.{j}.", a)
        sequence = layer_norm(sequence, t["encoder.norm.weight"], t["encoder.norm.bias"], 1e-5)
    else:
        sequence = sequence + sinusoidal(len(sequence), sequence.shape[1])
        for i in range(int(a["num_layers"])):
            sequence = encoder_layer(sequence, t, f"seqTransEncoder.layers.{i}.", a)
    return sequence[0], (sequence[1] if len(tokens) == 2 else None)


def read_encoder(group):
    tensors = {name: group[name][()].astype(np.float64) for name in group}
    attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in group.attrs.items()}
    return tensors, attrs
