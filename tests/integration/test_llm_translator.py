"""The llm translator against a loopback HTTP server that speaks the chat-completions protocol.

The server is a stand-in started by the test on 127.0.0.1: it checks the protocol (request shape,
temperature 0, the key in the header only, caching, retries, strict parsing), not a model. Its
answers are scripted.
"""

from __future__ import annotations

import json
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest

from lancar_bench.language.llm import LLMTranslator, build_prompt, parse_answer
from lancar_bench.language.llm_client import ChatClient, LLMError
from lancar_bench.terrain import PROPERTY_NAMES

SECRET = "sk-test-0123456789-secret"
GOOD = json.dumps(
    {
        "restitution": "very low",
        "lateral_friction": "very low",
        "rolling_friction": "low",
        "stiffness": "high",
        "damping": "unknown",
    }
)


class StandInChatServer:
    """A scripted chat-completions endpoint on loopback; records every request."""

    def __init__(self, answers):
        self.answers = list(answers)
        self.requests = []
        server = self

        class Handler(BaseHTTPRequestHandler):
            def do_POST(self):  # noqa: N802 - http.server's name
                body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
                headers = {k.lower(): v for k, v in self.headers.items()}
                server.requests.append({"path": self.path, "headers": headers, "body": body})
                answer = server.answers.pop(0) if server.answers else GOOD
                if isinstance(answer, int):
                    self.send_response(answer)
                    self.end_headers()
                    self.wfile.write(b'{"error": {"message": "scripted failure"}}')
                    return
                payload = {
                    "id": "chatcmpl-test",
                    "object": "chat.completion",
                    "created": 0,
                    "model": body["model"],
                    "choices": [
                        {
                            "index": 0,
                            "finish_reason": "stop",
                            "message": {"role": "assistant", "content": answer},
                        }
                    ],
                    "usage": {"prompt_tokens": 1, "completion_tokens": 1, "total_tokens": 2},
                }
                data = json.dumps(payload).encode()
                self.send_response(200)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(data)))
                self.end_headers()
                self.wfile.write(data)

            def log_message(self, *args):
                pass

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.httpd.server_address[1]}/v1"
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.httpd.shutdown()
        self.httpd.server_close()


def translator(server, tmp_path, **kwargs):
    client = ChatClient(
        base_url=server.url,
        model="stand-in",
        api_key=SECRET,
        cache_dir=tmp_path / "cache",
        max_retries=0,
        timeout=10,
    )
    return LLMTranslator(client, **kwargs)


TEXT = "The spot is walking on a mountain road covered by ice. It's snowy now."


def test_protocol_request_shape_temperature_zero_and_key_only_in_the_header(tmp_path):
    with StandInChatServer([GOOD]) as server:
        result = translator(server, tmp_path).translate(TEXT)
    assert result.levels["lateral_friction"] == "very low" and result.levels["damping"] is None
    (request,) = server.requests
    assert request["path"] == "/v1/chat/completions"
    assert request["body"]["temperature"] == 0
    assert request["body"]["model"] == "stand-in"
    assert request["headers"]["authorization"] == f"Bearer {SECRET}"
    prompt = request["body"]["messages"][-1]["content"]
    for section in ("## Task", "## Terrain properties", "## Examples", "## Input", "## Output format"):
        assert section in prompt
    assert TEXT in prompt
    for number, prop in enumerate(PROPERTY_NAMES, start=1):
        assert f"Q{number}. What is the {prop} level" in prompt  # one multiple-choice question each


def test_a_rerun_makes_no_call_and_the_cache_replays_offline_without_a_key(tmp_path):
    with StandInChatServer([GOOD]) as server:
        first = translator(server, tmp_path).translate(TEXT)
        assert len(server.requests) == 1
        again = translator(server, tmp_path).translate(TEXT)
        assert len(server.requests) == 1  # served from the cache
    # Offline, no key, endpoint gone: the cache still answers.
    offline = ChatClient(base_url=server.url, model="stand-in", api_key=None, cache_dir=tmp_path / "cache")
    assert LLMTranslator(offline).translate(TEXT).levels == first.levels == again.levels


def test_the_api_key_never_reaches_the_cache(tmp_path):
    with StandInChatServer([GOOD]) as server:
        translator(server, tmp_path).translate(TEXT)
    files = list((tmp_path / "cache").iterdir())
    assert files
    for path in files:
        assert SECRET not in path.read_text()
    assert SECRET not in repr(ChatClient(api_key=SECRET))


def test_a_malformed_answer_is_retried_with_a_correction(tmp_path):
    with StandInChatServer(["I think it is icy.", GOOD]) as server:
        result = translator(server, tmp_path).translate(TEXT)
    assert result.levels["lateral_friction"] == "very low"
    assert len(server.requests) == 2
    correction = server.requests[1]["body"]["messages"][-1]["content"]
    assert "not in the required format" in correction


def test_persistent_malformed_answers_fail_clearly_after_a_bounded_number_of_attempts(tmp_path):
    bad = json.dumps({"restitution": "slippery", **{p: "low" for p in PROPERTY_NAMES[1:]}})
    with StandInChatServer([bad] * 5) as server:
        with pytest.raises(LLMError, match=r"no well-formed answer in 3 attempts.*'slippery' is not one of"):
            translator(server, tmp_path, max_attempts=3).translate(TEXT)
    assert len(server.requests) == 3
    assert not (tmp_path / "cache").exists() or not list((tmp_path / "cache").iterdir())  # nothing cached


def test_an_http_error_is_reported_without_the_key(tmp_path):
    with StandInChatServer([500]) as server:
        with pytest.raises(LLMError, match="HTTP 500") as caught:
            translator(server, tmp_path).translate(TEXT)
    assert SECRET not in str(caught.value)


def test_an_unreachable_endpoint_fails_clearly(tmp_path):
    client = ChatClient(
        base_url="http://127.0.0.1:9/v1", model="m", cache_dir=tmp_path, max_retries=0, timeout=2
    )
    with pytest.raises(LLMError, match="127.0.0.1:9"):
        LLMTranslator(client).translate(TEXT)


@pytest.mark.parametrize(
    "answer",
    [
        "not json",
        "[1, 2]",
        json.dumps({"restitution": "low"}),
        json.dumps({**{p: "low" for p in PROPERTY_NAMES}, "extra": "low"}),
        json.dumps({**{p: "low" for p in PROPERTY_NAMES}, "damping": 3}),
    ],
)
def test_strict_parsing_rejects_anything_but_the_five_levels_or_unknown(answer):
    with pytest.raises(ValueError):
        parse_answer(answer)


def test_parsing_accepts_a_fenced_json_answer():
    assert parse_answer(f"```json\n{GOOD}\n```")["stiffness"] == "high"


def test_the_prompt_is_stable_so_the_cache_key_is():
    assert build_prompt(TEXT) == build_prompt(TEXT)


def test_llm_describer_asks_for_a_low_level_sentence_and_caches_it(tmp_path):
    """The describer through the same client, against the stand-in server (protocol, not a model)."""
    from lancar_bench.language.describe import LLMDescriber

    sentence = "This environment has very low friction and very high damping."
    with StandInChatServer([sentence + "\nExtra chatter."]) as server:
        client = ChatClient(
            base_url=server.url, model="stand-in", api_key=SECRET, cache_dir=tmp_path, max_retries=0
        )
        describer = LLMDescriber(client)
        levels = {"lateral_friction": "very low", "damping": "very high"}
        assert describer.describe(levels) == sentence
        assert describer.describe(levels) == sentence  # cached: no second request
    assert len(server.requests) == 1
    prompt = server.requests[0]["body"]["messages"][-1]["content"]
    assert (
        "- lateral_friction (range 0 to 1): very low" in prompt
        and "- damping (range 0 to 0.5): very high" in prompt
    )
    assert "- restitution" not in prompt  # only the given levels are listed
