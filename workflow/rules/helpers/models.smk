# Input helpers and params of the models stage's rules (models.smk).


def encoder_arch():
    return {
        **config["local_models"]["encoder"],
        "img_size": config["envs"]["image_size"],
    }


def encoder_settings(wildcards):
    """Architecture and budget of one local encoder (the image size is the datasets')."""
    lm = config["local_models"]
    return {
        "arch": encoder_arch(),
        "objective": ENCODER_OBJECTIVES[wildcards.variant],
        "steps": config["scales"][SCALE]["training"]["encoder_steps"],
        "batch": lm["encoder_batch"],
        "lr": lm["encoder_lr"],
        "seed": config["seed"],
        "device": config["device"],
    }


def predictor_recipe(env, epochs=None):
    """The training recipe and budget every predictor trained here shares, local or on a
    released backbone: one definition, so the encoder swap cannot drift from the local models.
    """
    lm = config["local_models"]
    budget = per_env(config["scales"][SCALE]["training"]["predictor_epochs"], env)
    return {
        "epochs": int(epochs) if epochs else budget,
        "batch": lm["predictor_batch"],
        "lr": per_env(lm["predictor_lr"], env),
        "hist": lm["hist"],
        "rollout_steps": lm["rollout_steps"],
    }


def predictor_settings(wildcards):
    """Architecture and budget of one local predictor; the undertraining sweep sets its epochs."""
    return {
        "encoder_arch": encoder_arch(),
        "arch": config["local_models"]["predictor"],
        **predictor_recipe(wildcards.env, getattr(wildcards, "epochs", None)),
        "seed": config["seed"],
        "device": config["device"],
    }


def heldout_inputs(wildcards):
    """The development dataset, the encoder and each undertraining budget's predictor of one
    env and variant (the main predictor at the env's own budget), in `heldout_epochs` order.
    """
    where = {"env": wildcards.env, "variant": wildcards.variant}
    return {
        "data": path("dev_dataset", env=wildcards.env),
        "encoder": path("encoder", **where),
        "predictors": [
            (
                path("predictor", **where)
                if model == "local"
                else path("predictor_epochs", **where, epochs=epochs)
            )
            for epochs, model in undertraining_sweep(wildcards.env)
        ],
    }


def heldout_epochs(wildcards):
    return [epochs for epochs, _ in undertraining_sweep(wildcards.env)]


def heldout_settings(wildcards):
    """The training loss's window (as the predictors were trained) and the device."""
    lm = config["local_models"]
    return {
        "hist": lm["hist"],
        "rollout_steps": lm["rollout_steps"],
        "device": config["device"],
    }


def local_model(name):
    """Model name -> (encoder variant, predictor template): `local` is the main local model,
    `local_<variant>` an encoder-swap variant, `local_ep<N>` the undertraining sweep's
    N-epoch predictor on the main encoder."""
    variant, predictor = config["local_models"]["variant"], {}
    suffix = name.removeprefix("local").removeprefix("_")
    if suffix.startswith("ep"):
        predictor = {"epochs": suffix.removeprefix("ep")}
    elif suffix:
        variant = suffix
    return variant, predictor


def swap_settings(wildcards):
    """The official encoder swap's predictor on one released backbone: its architecture and
    the local predictors' training recipe and budget (the same for every backbone)."""
    return {
        "arch": swap_arch(config, wildcards.backbone, wildcards.env),
        **predictor_recipe(wildcards.env),
        "encode_batch": config["official"]["swap"]["encode_batch"],
        "seed": config["seed"],
        "device": config["device"],
    }


def swap_backbone(model):
    """The released backbone of an official encoder-swap model name (None for other models)."""
    name = model.removeprefix("official_")
    return name if model.startswith("official_") and name in OFFICIAL_SWAP else None


def model_files(wildcards):
    """Encoder and predictor of the scored model: trained locally, a released encoder under a
    predictor trained here (the official encoder swap), or the fetched releases; a plug-in's
    declared input files."""
    if wildcards.model in PLUGINS:  # the files a plug-in declared, per env
        spec = PLUGINS[wildcards.model]
        return {k: v.format(env=wildcards.env) for k, v in spec.inputs.items()}
    backbone = swap_backbone(wildcards.model)
    if backbone:
        return {
            "encoder": path("checkpoint", name=backbone),
            "predictor": path("swap_predictor", env=wildcards.env, backbone=backbone),
        }
    if wildcards.model == "lewm":  # the end-to-end JEPA: its own two files
        where = {"env": wildcards.env}
        return {
            "encoder": path("lewm_encoder", **where),
            "predictor": path("lewm_predictor", **where),
        }
    if wildcards.model == "proprio_only":  # the control: a predictor file only
        return {"predictor": path("proprio_predictor", env=wildcards.env)}
    if wildcards.model.startswith("local"):
        variant, epochs = local_model(wildcards.model)
        where = {"env": wildcards.env, "variant": variant}
        return {
            "encoder": path("encoder", **where),
            "predictor": path(
                "predictor_epochs" if epochs else "predictor", **where, **epochs
            ),
        }
    official = config["official"]
    name = official["envs"][wildcards.env]["checkpoint"]
    return {
        "encoder": path("checkpoint", name=official["encoder"]["checkpoint"]),
        "predictor": path("checkpoint", name=name),
    }
