"""Agents whose trainings are the same computation are trained once.

An agent's training is decided by its backbone, hyper-parameters, budget, seed and scenario, and by
what its policy observes: the sensors, and the context vector its method's encoder gives each
sentence training can speak (:func:`~lancar_bench.language.training_sentences.training_variants`).
The env, the terrain order and the sentences drawn per episode do not depend on the method. So two
methods whose encoders agree on every training sentence train the same agent to the last bit:
Embedding with the lexicon and Oracle do, since the lexicon reads every describer sentence exactly.
The run trains one of them and commits the same agent for the other, its ``config.json`` saying
whose training it is (``shared_training``); the two still differ at evaluation, where their
encoders read the cases' sentences.
"""

from __future__ import annotations

import hashlib
import json
from functools import lru_cache
from typing import Any

import numpy as np

from lancar_bench.language.training_sentences import training_variants
from lancar_bench.layout import CONFIG_FILE
from lancar_bench.matrix import TrainCell
from lancar_bench.registry import load_encoder, load_scenario

IGNORED = ("method", "encoder_options")
"""Training settings that matter only through the context vectors, which the fingerprint reads."""


def training_fingerprint(training: Any) -> str:
    """A digest of what decides the training of ``training`` (a resolved ``TrainingConfig``)."""
    settings = {k: v for k, v in training.as_dict().items() if k not in IGNORED}
    digest = hashlib.sha256(json.dumps(settings, sort_keys=True, default=str).encode())
    options = json.dumps(training.encoder_options, sort_keys=True, default=str)
    digest.update(_context_digest(training.scenario, training.method, options))
    return digest.hexdigest()[:16]


@lru_cache(maxsize=64)
def _context_digest(scenario: str, method: str, encoder_options: str) -> bytes:
    """What the encoder gives every training sentence: computed once per run, not once per seed."""
    pack = load_scenario(scenario)
    encoder = load_encoder(method, pack, **json.loads(encoder_options))
    digest = hashlib.sha256(f"dim={encoder.dim}".encode())
    for entry in training_variants(pack):
        digest.update(np.asarray(encoder.encode(entry, "train"), dtype=np.float32).tobytes())
    return digest.digest()


def twin_files(
    files: dict[str, bytes], twin: TrainCell, twin_training: Any, source: TrainCell
) -> dict[str, bytes]:
    """The agent folder ``files`` trained as ``source``, as the agent of ``twin``."""
    record = json.loads(files[CONFIG_FILE])
    record["config"] = twin_training.as_dict()
    record["shared_training"] = {
        "trained_as": source.key,
        "why": "the same training: both encoders give every training sentence the same context vector",
    }
    return {**files, CONFIG_FILE: json.dumps(record, indent=2).encode()}
