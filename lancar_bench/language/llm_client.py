"""A cached client for any OpenAI-compatible chat-completions endpoint.

OpenAI, vLLM, Ollama and llama.cpp's server all speak ``POST {base_url}/chat/completions``.
Answers are cached on disk keyed by (endpoint, model, prompt), so a rerun makes no calls and a
cached run replays offline for anyone, with no key. The API key is sent in the request header
only: it never reaches a cache file, a result, a log or an error message.

Settings come from arguments, else the usual environment variables:

=========== ======================================= ===============================
setting     environment                              default
=========== ======================================= ===============================
base URL    ``OPENAI_BASE_URL``                      ``https://api.openai.com/v1``
model       ``LANCAR_BENCH_LLM_MODEL``, ``OPENAI_MODEL`` ``gpt-4o``
API key     ``OPENAI_API_KEY``                       none (fine for local servers)
cache       ``LANCAR_BENCH_CACHE``                   ``~/.cache/lancar-bench``
=========== ======================================= ===============================
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Any

from lancar_bench.atomic import write_text_atomic
from lancar_bench.errors import LancarError

DEFAULT_BASE_URL = "https://api.openai.com/v1"
DEFAULT_MODEL = "gpt-4o"
Messages = list[dict[str, str]]


class LLMError(LancarError):
    """The endpoint failed, or its answers could not be used."""


class DependencyNotInstalled(LancarError):  # noqa: N818 - Gymnasium's name for this error
    """An optional dependency is needed for this feature."""


def default_cache_dir() -> Path:
    """Where answers are cached: ``$LANCAR_BENCH_CACHE/llm`` or ``~/.cache/lancar-bench/llm``."""
    root = os.environ.get("LANCAR_BENCH_CACHE") or Path.home() / ".cache" / "lancar-bench"
    return Path(root) / "llm"


class ChatClient:
    """Temperature-0 chat completions with an on-disk answer cache.

    Args:
        base_url: endpoint root, e.g. ``http://127.0.0.1:8000/v1`` for a local vLLM server.
        model: model name as the endpoint knows it.
        api_key: bearer token; read from ``OPENAI_API_KEY`` when None.
        cache_dir: answer cache folder; :func:`default_cache_dir` when None.
        timeout: seconds per request.
        max_retries: transport-level retries (connection errors, 429, 5xx) per request.
    """

    def __init__(
        self,
        base_url: str | None = None,
        model: str | None = None,
        api_key: str | None = None,
        cache_dir: str | Path | None = None,
        timeout: float = 60.0,
        max_retries: int = 2,
    ) -> None:
        self.base_url = (base_url or os.environ.get("OPENAI_BASE_URL") or DEFAULT_BASE_URL).rstrip("/")
        self.model = model or os.environ.get("LANCAR_BENCH_LLM_MODEL") or os.environ.get("OPENAI_MODEL")
        self.model = self.model or DEFAULT_MODEL
        self._api_key = api_key if api_key is not None else os.environ.get("OPENAI_API_KEY")
        self.cache_dir = Path(cache_dir) if cache_dir is not None else default_cache_dir()
        self.timeout = timeout
        self.max_retries = max_retries
        self.calls = 0  # requests actually sent (cache hits do not count)
        self._client: Any = None

    def __repr__(self) -> str:  # never shows the key
        return f"ChatClient(base_url={self.base_url!r}, model={self.model!r})"

    def cache_key(self, messages: Messages) -> str:
        """SHA-256 of (endpoint, model, prompt): the cache file name."""
        payload = json.dumps(
            {"endpoint": self.base_url, "model": self.model, "messages": messages},
            sort_keys=True,
            ensure_ascii=False,
        )
        return hashlib.sha256(payload.encode()).hexdigest()

    def cached(self, messages: Messages) -> str | None:
        """The cached answer to ``messages``, or None."""
        path = self.cache_dir / f"{self.cache_key(messages)}.json"
        if not path.is_file():
            return None
        try:
            return str(json.loads(path.read_text())["answer"])
        except (json.JSONDecodeError, KeyError):
            return None  # a damaged entry is treated as a miss and rewritten

    def store(self, messages: Messages, answer: str) -> None:
        """Cache ``answer`` atomically (a killed run never leaves a partial entry)."""
        entry = {"endpoint": self.base_url, "model": self.model, "messages": messages, "answer": answer}
        path = self.cache_dir / f"{self.cache_key(messages)}.json"
        write_text_atomic(path, json.dumps(entry, ensure_ascii=False, indent=1))

    def complete(self, messages: Messages, use_cache: bool = True) -> str:
        """The model's answer at temperature 0, from the cache when it is there."""
        if use_cache:
            hit = self.cached(messages)
            if hit is not None:
                return hit
        answer = self._request(messages)
        if use_cache:
            self.store(messages, answer)
        return answer

    def _request(self, messages: Messages) -> str:
        client = self._openai()
        import openai

        self.calls += 1
        try:
            response = client.chat.completions.create(model=self.model, messages=messages, temperature=0)
        except openai.APIStatusError as error:
            raise LLMError(
                f"chat endpoint {self.base_url} answered HTTP {error.status_code} for model {self.model!r}"
            ) from None
        except openai.APIError as error:
            raise LLMError(f"chat endpoint {self.base_url} failed: {type(error).__name__}") from None
        try:
            content = response.choices[0].message.content
        except (AttributeError, IndexError):
            raise LLMError(f"chat endpoint {self.base_url} returned no choices") from None
        return content or ""

    def _openai(self) -> Any:
        if self._client is None:
            try:
                import openai
            except ImportError:
                raise DependencyNotInstalled(
                    'the llm translator needs the openai client: pip install "lancar-bench[llm]"'
                ) from None
            self._client = openai.OpenAI(
                base_url=self.base_url,
                # Local servers need no key, but the client insists on one being set.
                api_key=self._api_key or "not-needed",
                timeout=self.timeout,
                max_retries=self.max_retries,
            )
        return self._client
