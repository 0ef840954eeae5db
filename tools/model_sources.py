"""Where each source keeps its encoder and decoder in a state_dict, and the
names kpe reads them under (engine/encode/encoder_weights.h,
engine/decode/decoder_weights.h): the name mapping of export_model.py.

A source's part (encoder or decoder) lives under the first of its prefixes
that holds the part's marker tensor:
  temos   TEMOS (Mathux/TEMOS): a Lightning checkpoint's "motionencoder." /
          "motiondecoder.", or the state_dict of ActorAgnosticEncoder /
          ActorAgnosticDecoder itself (the text encoder is never taken).
  tmr     TMR (Mathux/TMR): "motion_encoder." / "motion_decoder.", or
          motion_encoder.pt / motion_decoder.pt (ACTORStyleEncoder /
          ACTORStyleDecoder state_dicts).
  actor   ACTOR (Mathux/ACTOR): the model's "encoder." (Encoder_TRANSFORMER)
          and "decoder." (Decoder_TRANSFORMER).
  mld     MLD (ChenFengYe/motion-latent-diffusion): a Lightning checkpoint's
          "vae." (MldVae), or MldVae's own state_dict.
  module  the canonical names already.
"""

import re

from checkpoint_reader import CheckpointError, shown

SOURCES = ("temos", "tmr", "actor", "mld", "module")

ENCODER_PREFIXES = {"temos": ("motionencoder.", ""), "tmr": ("motion_encoder.", ""), "actor": ("encoder.",),
                    "mld": ("vae.", ""), "module": ("",)}
DECODER_PREFIXES = {"temos": ("motiondecoder.", ""), "tmr": ("motion_decoder.", ""), "actor": ("decoder.",),
                    "mld": ("vae.", ""), "module": ("",)}

# Tensors that say a part is there (after the prefix).
ENCODER_MARKER = re.compile(r"^(seqTransEncoder\.layers\.0\.|encoder\.middle_block\.)")
DECODER_MARKER = re.compile(r"^(seqTransDecoder\.|finallayer\.weight$|final_layer\.weight$|decoder\.middle_block\.)")

# The tensors of each part (after the prefix, before renaming); the rest is
# another part, another model (a text encoder, a denoiser) or a computed buffer.
ENCODER_KEYS = {
    "temos": re.compile(r"^(skel_embedding\.|mu_token$|logvar_token$|emb_token$|seqTransEncoder\.)"),
    "tmr": re.compile(r"^(projection\.|tokens$|seqTransEncoder\.)"),
    "actor": re.compile(r"^(skelEmbedding\.|muQuery$|sigmaQuery$|mu_layer\.|sigma_layer\.|seqTransEncoder\.)"),
    "mld": re.compile(r"^(skel_embedding\.|global_motion_token$|query_pos_encoder\.pe$|dist_layer\.|encoder\.)"),
}
ENCODER_KEYS["module"] = re.compile(ENCODER_KEYS["temos"].pattern + "|" + ENCODER_KEYS["mld"].pattern)
ACTOR_DECODER_KEY = re.compile(r"^(seqTransDecoder\.|finallayer\.|final_layer\.|actionBiases$)")
MLD_DECODER_KEY = re.compile(r"^(decoder\.|query_pos_decoder\.pe$|final_layer\.)")
COMPUTED_BUFFERS = re.compile(r"(^|\.)(sequence_pos_encoder|sequence_pos_encoding)\.pe$")

ENCODER_LAYER_KEY = re.compile(r"^seqTransEncoder\.layers\.(\d+)\.")
DECODER_LAYER_KEY = re.compile(r"^seqTransDecoder\.layers\.(\d+)\.")
MLD_INPUT_BLOCK_KEY = re.compile(r"^(encoder|decoder)\.input_blocks\.(\d+)\.")


def part_prefix(state, source, part):
    """The prefix `part` ("encoder" | "decoder") of `source` lives under in
    `state`, or None when the state holds no such part."""
    prefixes, marker = (ENCODER_PREFIXES, ENCODER_MARKER) if part == "encoder" else (DECODER_PREFIXES, DECODER_MARKER)
    for prefix in prefixes[source]:
        if any(key.startswith(prefix) and marker.match(key[len(prefix):]) for key in state):
            return prefix
    return None


def floats(key, value):
    if not value.is_floating_point():
        raise CheckpointError(f"{shown(key)} is a {value.dtype} tensor, not a floating-point weight")
    return value.detach().to("cpu").float().numpy()


def part_state(state, source, part, prefix, keys):
    """`state`'s tensors of `part` under `prefix`, the prefix dropped, as float32 numpy arrays."""
    out = {}
    for key, value in state.items():
        if not key.startswith(prefix):
            continue
        name = key[len(prefix):]
        if COMPUTED_BUFFERS.search(name) or not keys.match(name):
            continue
        out[name] = floats(key, value)
    return out


def encoder_tensors(state, source):
    """(canonical encoder tensors, architecture) of `state`, or (None, None)
    when it holds no encoder."""
    prefix = part_prefix(state, source, "encoder")
    if prefix is None:
        return None, None
    raw = part_state(state, source, "encoder", prefix, ENCODER_KEYS[source])
    if source == "mld" or "encoder.middle_block.linear1.weight" in raw:
        return mld_encoder(raw, source), "mld"
    out = {}
    for name, value in raw.items():
        if source == "tmr" and name.startswith("projection."):
            name = "skel_embedding." + name[len("projection."):]
        if source == "actor":
            if name.startswith(("mu_layer.", "sigma_layer.")):
                raise CheckpointError("the actor source is ACTOR's average_encoder ablation (mu_layer, sigma_layer); "
                                      "only the query-token encoder is supported")
            name = {"muQuery": "mu_token", "sigmaQuery": "logvar_token"}.get(name, name)
            name = name.replace("skelEmbedding.", "skel_embedding.", 1)
        if source == "tmr" and name == "tokens":
            if value.ndim != 2 or value.shape[0] not in (1, 2):
                raise CheckpointError(f"tokens has shape {list(value.shape)}, not [2, d] (a VAE) or [1, d]")
            out["mu_token"] = value[0].copy()
            if value.shape[0] == 2:
                out["logvar_token"] = value[1].copy()
            continue
        # TEMOS without a VAE: one embedding token, the computation of TMR's [1, d] tokens.
        out["mu_token" if name == "emb_token" else name] = value
    architecture = {"temos": "temos", "tmr": "tmr", "actor": "actor"}.get(source)
    if architecture is None:  # module: what the tokens say
        tokens = out.get("mu_token")
        architecture = "actor" if tokens is not None and tokens.ndim == 2 else "temos"
    if "logvar_token" not in out and architecture == "temos":
        architecture = "tmr"
    return out, architecture


def mld_encoder(raw, source):
    if any(name.startswith("dist_layer.") for name in raw):
        raise CheckpointError(f"the {source} source is MLD's MLP_DIST ablation (dist_layer); only the released "
                              "global_motion_token [2, d] distribution is supported")
    tokens = raw.get("global_motion_token")
    if tokens is not None and (tokens.ndim != 2 or tokens.shape[0] != 2):
        raise CheckpointError(f"global_motion_token has shape {list(tokens.shape)}, not [2, d] (latent_size 1, "
                              "as MLD's released configs)")
    return raw


def decoder_tensors(state, source):
    """The canonical decoder tensors of `state`, or None when it holds no decoder."""
    prefix = part_prefix(state, source, "decoder")
    if prefix is None:
        return None
    mld = source == "mld" or any(k.startswith(prefix + "decoder.middle_block.") for k in state)
    out = part_state(state, source, "decoder", prefix, MLD_DECODER_KEY if mld else ACTOR_DECODER_KEY)
    if mld:
        if "decoder.middle_block.multihead_attn.in_proj_weight" not in out:
            raise CheckpointError(f"the {source} source is MLD's arch all_encoder (no cross-attention); "
                                  "only arch encoder_decoder is supported")
        return out
    if "final_layer.weight" in out and source in ("temos", "tmr"):
        out = {("finallayer." + k[len("final_layer."):] if k.startswith("final_layer.") else k): v
               for k, v in out.items()}
    if "finallayer.weight" not in out:
        raise CheckpointError(f"no finallayer (or final_layer) weight in the {source} source"
                              + (" (is --source right?)" if source == "module" else ""))
    return out


def canonical_tensors(state, source):
    """The decoder's tensors of `state` under canonical names (the decoder
    fixtures' entry point); CheckpointError when there is no decoder."""
    out = decoder_tensors(state, source)
    if out is None:
        raise CheckpointError(f"no decoder (seqTransDecoder.*, finallayer.* or MLD's decoder.*) in the {source} source")
    return out


def matrix(tensors, name):
    """The 2-D weight `name` of `tensors`; CheckpointError when it is absent or not 2-D."""
    if name not in tensors:
        raise CheckpointError(f"no {name} in the source")
    if tensors[name].ndim != 2:
        raise CheckpointError(f"{name} has shape {list(tensors[name].shape)}, not [rows, columns]")
    return tensors[name]


def is_mld(tensors):
    return "decoder.middle_block.linear1.weight" in tensors


def hyperparameters(tensors, nhead, activation, norm_first, layer_norm_eps, output):
    """The /decoder attributes: what the tensors give, then the options."""
    if is_mld(tensors):
        blocks = {int(m.group(2)) for m in map(MLD_INPUT_BLOCK_KEY.match, tensors) if m}
        architecture, num_layers, final = "mld", 2 * len(blocks) + 1, "final_layer.weight"
        ff = matrix(tensors, "decoder.middle_block.linear1.weight").shape[0]
    else:
        layers = {int(m.group(1)) for m in map(DECODER_LAYER_KEY.match, tensors) if m}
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


def encoder_hyperparameters(tensors, architecture, nhead, activation, norm_first, layer_norm_eps, input_kind):
    """The /encoder attributes: what the tensors give, then the options."""
    embedding = matrix(tensors, "skel_embedding.weight")
    if architecture == "mld":
        blocks = {int(m.group(2)) for m in map(MLD_INPUT_BLOCK_KEY.match, tensors) if m}
        num_layers = 2 * len(blocks) + 1
        ff = matrix(tensors, "encoder.middle_block.linear1.weight").shape[0]
    else:
        num_layers = len({int(m.group(1)) for m in map(ENCODER_LAYER_KEY.match, tensors) if m})
        ff = matrix(tensors, "seqTransEncoder.layers.0.linear1.weight").shape[0]
    return {
        "architecture": architecture,
        "d_model": embedding.shape[0],
        "nhead": nhead,
        "num_layers": num_layers,
        "dim_feedforward": ff,
        "input_dim": embedding.shape[1],
        "activation": activation,
        "norm_first": int(norm_first),
        "layer_norm_eps": float(layer_norm_eps),
        "input_kind": input_kind,
    }


def write_group(h5file, name, tensors, attrs, compress=False):
    """Writes group `name` ("encoder" | "decoder") into an open h5py File.
    `compress`: shuffle + gzip (the small committed fixtures use it; readers
    decode it transparently)."""
    import numpy as np
    group = h5file.create_group(name)
    for key, value in sorted(tensors.items()):
        options = {"compression": "gzip", "compression_opts": 9, "shuffle": True} if compress and value.size > 64 else {}
        group.create_dataset(key, data=np.ascontiguousarray(value, dtype=np.float32), **options)
    for key, value in attrs.items():
        group.attrs[key] = value


def write_decoder_group(h5file, tensors, attrs, compress=False):
    write_group(h5file, "decoder", tensors, attrs, compress)
