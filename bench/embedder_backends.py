"""Other inference runtimes as embedder paths (ONNX Runtime, OpenVINO), against raw sentence-transformers fp32 and
torch bf16 autocast, side by side in one process: sentences/s (fresh pendulum sentences, batch 64, best of
interleaved rounds) and reward error, the largest |cos(g, s) - cos_fp32(g, s)| over 512 fresh sentences. The target
(issue "Fast") is 6x raw fp32 at a reward error of at most 1e-3.

Neither runtime is a dependency of the service; this bench measures whichever is installed beside the dev
environment (at least one):

    pip install onnxruntime onnx openvino   # or: pip install --target /tmp/rt ...; PYTHONPATH=/tmp/rt
    python bench/embedder_backends.py [--threads 1] [--seconds 4] [--rounds 3]

ONNX Runtime: the model is exported once (torch.onnx, opset 17) to bench/results/onnx/, then quantized with dynamic
int8 (per-channel weights). OpenVINO: the torch module is converted in memory (openvino.convert_model, dynamic batch
and length) and compiled for the CPU at f32 and at bf16 (INFERENCE_PRECISION_HINT; AMX where the CPU has it).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _results import save_results
from embedder import GOAL, fresh_descriptions
from linguafluid.embedder.encoder import SentenceEncoder
from linguafluid.embedder.models import resolve_model
from sentence_transformers import SentenceTransformer

OUT = Path(__file__).resolve().parent / "results"
Encode = Callable[[list[str]], np.ndarray]


def export(model: SentenceTransformer, path: Path) -> None:
    encoded = model.tokenizer(fresh_descriptions(4), padding=True, return_tensors="pt")
    axes = {0: "batch", 1: "tokens"}
    torch.onnx.export(
        model[0].auto_model.eval(),
        (encoded["input_ids"], encoded["attention_mask"]),
        str(path),
        input_names=["input_ids", "attention_mask"],
        output_names=["hidden"],
        dynamic_axes={"input_ids": axes, "attention_mask": axes, "hidden": axes},
        opset_version=17,
        dynamo=False,
    )


def mean_pool(hidden: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """sentence-transformers' mean pooling and normalisation, in numpy."""
    weights = mask[..., None].astype(np.float32)
    vectors = (hidden * weights).sum(1) / np.clip(weights.sum(1), 1e-9, None)
    return vectors / np.linalg.norm(vectors, axis=1, keepdims=True)


def onnx_paths(model: SentenceTransformer, name: str, threads: int) -> tuple[dict[str, Encode], str] | None:
    """ONNX Runtime at fp32 and dynamic int8, with its version; None where it is not installed."""
    try:
        import onnxruntime as ort
        from onnxruntime.quantization import QuantType, quantize_dynamic
    except ImportError:
        return None
    folder = OUT / "onnx"
    folder.mkdir(parents=True, exist_ok=True)
    fp32_path, int8_path = folder / f"{name}.onnx", folder / f"{name}.int8.onnx"
    if not fp32_path.exists():
        export(model, fp32_path)
    if not int8_path.exists():
        quantize_dynamic(str(fp32_path), str(int8_path), weight_type=QuantType.QInt8, per_channel=True)
    options = ort.SessionOptions()
    options.intra_op_num_threads = threads
    options.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL

    def path(file: Path) -> Encode:
        session = ort.InferenceSession(str(file), options, providers=["CPUExecutionProvider"])
        return _runtime_encoder(model, lambda feeds: session.run(None, feeds)[0])

    return {"onnxruntime fp32": path(fp32_path), "onnxruntime int8 (dynamic)": path(int8_path)}, ort.__version__


def openvino_paths(model: SentenceTransformer, threads: int) -> tuple[dict[str, Encode], str] | None:
    """OpenVINO at f32 and bf16, with its version; None where it is not installed."""
    try:
        import openvino as ov
    except ImportError:
        return None
    encoded = model.tokenizer(fresh_descriptions(4), padding=True, return_tensors="pt")
    example = {name: encoded[name] for name in ("input_ids", "attention_mask")}
    converted = ov.convert_model(model[0].auto_model.eval(), example_input=example)
    core = ov.Core()

    def path(precision: str) -> Encode:
        settings = {"INFERENCE_NUM_THREADS": threads, "INFERENCE_PRECISION_HINT": precision}
        settings["PERFORMANCE_HINT"] = "LATENCY"
        request = core.compile_model(converted, "CPU", settings).create_infer_request()
        return _runtime_encoder(model, lambda feeds: request.infer(feeds)[0])

    return {"openvino f32": path("f32"), "openvino bf16": path("bf16")}, ov.__version__


def _runtime_encoder(model: SentenceTransformer, run: Callable[[dict[str, np.ndarray]], np.ndarray]) -> Encode:
    """Tokenize with the model's own tokenizer, run the transformer on a runtime, pool and normalise in numpy."""

    def encode(texts: list[str]) -> np.ndarray:
        encoded = model.tokenizer(texts, padding=True, truncation=True, return_tensors="np")
        feeds = {name: encoded[name].astype(np.int64) for name in ("input_ids", "attention_mask")}
        return mean_pool(run(feeds), encoded["attention_mask"])

    return encode


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--model", default="all-mpnet-base-v2")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--seconds", type=float, default=4.0)
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    model = SentenceTransformer(resolve_model(args.model), device="cpu")
    runtimes = {
        "onnxruntime": onnx_paths(model, args.model, args.threads),
        "openvino": openvino_paths(model, args.threads),
    }
    versions = {name: found[1] for name, found in runtimes.items() if found is not None}
    if not versions:
        raise SystemExit("bench/embedder_backends.py needs onnxruntime (and onnx) or openvino: pip install them")

    def fp32(texts: list[str]) -> np.ndarray:
        return model.encode(texts, batch_size=64, normalize_embeddings=True)

    def bf16(texts: list[str]) -> np.ndarray:
        with torch.inference_mode(), torch.autocast("cpu", dtype=torch.bfloat16):
            return model.encode(texts, batch_size=64, normalize_embeddings=True)

    service = SentenceEncoder(args.model, resolve_model(args.model), device="cpu", precision="bf16")
    paths: dict[str, Encode] = {
        "sentence-transformers fp32": fp32,
        "torch bf16 autocast": bf16,
        "service encoder, eager bf16": service.encode,
    }
    for found in runtimes.values():
        if found is not None:
            paths |= found[0]
    texts = fresh_descriptions(512)
    reference = fp32(texts) @ fp32([GOAL])[0]
    errors = {
        name: float(np.abs(encode(texts) @ encode([GOAL])[0] - reference).max()) for name, encode in paths.items()
    }
    rates: dict[str, list[float]] = {name: [] for name in paths}
    for _ in range(args.rounds):
        for name, encode in paths.items():
            encode(fresh_descriptions(64))
            done, start = 0, time.perf_counter()
            while time.perf_counter() - start < args.seconds:
                done += len(encode(fresh_descriptions(64)))
            rates[name].append(done / (time.perf_counter() - start))
    base = max(rates["sentence-transformers fp32"])
    rows = {}
    for name in paths:
        best = max(rates[name])
        rows[name] = {"sentences_per_s": best, "x_raw_fp32": best / base, "reward_error": errors[name]}
        print(f"{name:30s} {best:7.0f} sentences/s  {best / base:5.2f}x raw fp32  reward error {errors[name]:.1e}")
    save_results(OUT / "embedder_backends.json", model=args.model, threads=args.threads, runtimes=versions, paths=rows)


if __name__ == "__main__":
    main()
