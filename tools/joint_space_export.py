"""The joint space's weights file (docs/file-layouts.md#joint-space-model):
/motion_encoder and /kp_encoder in the /encoder layout (architecture temos),
/motion_decoder and /kp_decoder in the /decoder layout (architecture actor),
the representation's attributes and its normalisation at the root. Written
beside OUT and renamed, so that no partial file is left."""
import os

import h5py
import numpy as np

from model_sources import write_group

FEATURE_DIM = 51
KP_DIM = 392


def tensors_of(module):
    return {name: value.detach().cpu().numpy().astype(np.float32) for name, value in module.state_dict().items()}


def encoder_attrs(config, input_dim, input_kind):
    return {"architecture": "temos", "d_model": config["d_model"], "nhead": config["nhead"],
            "num_layers": config["layers"], "dim_feedforward": config["ff"], "input_dim": input_dim,
            "activation": "gelu", "norm_first": 0, "layer_norm_eps": 1e-5, "input_kind": input_kind}


def decoder_attrs(config, output_dim, output):
    return {"architecture": "actor", "d_model": config["d_model"], "nhead": config["nhead"],
            "num_layers": config["layers"], "dim_feedforward": config["ff"], "output_dim": output_dim,
            "activation": "gelu", "norm_first": 0, "layer_norm_eps": 1e-5, "output": output}


def export(path, model, config, mean, std, skeleton, step):
    temporary = os.path.join(os.path.dirname(os.path.abspath(path)), "." + os.path.basename(path) + ".tmp")
    try:
        with h5py.File(temporary, "w") as f:
            write_group(f, "motion_encoder", tensors_of(model.motion_encoder), encoder_attrs(config, FEATURE_DIM, "raw"))
            write_group(f, "kp_encoder", tensors_of(model.kp_encoder), encoder_attrs(config, KP_DIM, "kp"))
            write_group(f, "motion_decoder", tensors_of(model.motion_decoder), decoder_attrs(config, FEATURE_DIM, "raw"))
            write_group(f, "kp_decoder", tensors_of(model.kp_decoder), decoder_attrs(config, KP_DIM, "kp"))
            f.create_dataset("mean", data=np.asarray(mean, np.float32))
            f.create_dataset("std", data=np.asarray(std, np.float32))
            root = {
                "model": "kpe joint space",
                "representation": "kp17 pelvis + joints - pelvis, canonical",
                "feature_dim": FEATURE_DIM,
                "kp_dim": KP_DIM,
                "fps": 15.0,
                "frame_step": 2,
                "canonical_facing": "hips",
                "skeleton": skeleton,
                "kp_profile": "paper",
                "memory_order": "z_m z_p",
                "steps": int(step),
                "min_frames": config["min_frames"],
                "max_frames": config["max_frames"],
                "seed": config["seed"],
            }
            for key, value in root.items():
                f.attrs[key] = value
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)
