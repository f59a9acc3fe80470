#!/usr/bin/env python3
"""A client of `graspcell serve` (docs/serve.md), standard library only.

Usage:
  tools/serve_client.py [--url URL] [--token-file F] health | version | grippers
  tools/serve_client.py [--url URL] [--token-file F] plan --left L.png --right R.png --camera camera.yaml
                        [--weights W.yaml] [--grippers a,b] [--top-k K] [--retries N]
  tools/serve_client.py [--url URL] [--token-file F] plan --cloud CLOUD.ply|.pcd [...]

Prints the answer's JSON on stdout. Exit status: 0 answered (2xx), 1 an error
answer (its `error` text on stderr) or no answer, 2 usage. A 429 is retried
after its Retry-After, up to --retries times. From Python: plan(url, files,
fields, token) returns the decoded answer or raises ServeError.
"""
import argparse
import json
import os
import sys
import time
import urllib.error
import urllib.request
import uuid


class ServeError(Exception):
    """An error answer: its HTTP status and its {error, field, line} body."""

    def __init__(self, status, body):
        super().__init__(f"HTTP {status}: {body.get('error', body)}")
        self.status = status
        self.body = body


def multipart(files, fields):
    """The body and Content-Type of a multipart/form-data request.

    files: {field: path}, sent under the file's own name; fields: {field: text}."""
    boundary = uuid.uuid4().hex
    chunks = []
    for name, path in files.items():
        with open(path, "rb") as f:
            data = f.read()
        filename = os.path.basename(path)
        chunks.append(f'--{boundary}\r\nContent-Disposition: form-data; name="{name}"; filename="{filename}"\r\n'
                      f"Content-Type: application/octet-stream\r\n\r\n".encode() + data + b"\r\n")
    for name, value in fields.items():
        chunks.append(f'--{boundary}\r\nContent-Disposition: form-data; name="{name}"\r\n\r\n{value}\r\n'.encode())
    chunks.append(f"--{boundary}--\r\n".encode())
    return b"".join(chunks), f"multipart/form-data; boundary={boundary}"


def call(url, path, token=None, body=None, content_type=None, retries=0):
    """GET (body None) or POST `path`; the decoded answer. Raises ServeError on an error answer."""
    headers = {"Authorization": f"Bearer {token}"} if token else {}
    if content_type:
        headers["Content-Type"] = content_type
    for attempt in range(retries + 1):
        request = urllib.request.Request(url.rstrip("/") + path, data=body, headers=headers)
        try:
            with urllib.request.urlopen(request) as answer:
                return json.load(answer)
        except urllib.error.HTTPError as e:
            error = json.loads(e.read() or b"{}")
            if e.code == 429 and attempt < retries:
                time.sleep(float(e.headers.get("Retry-After", "1")))
                continue
            raise ServeError(e.code, error) from None


def plan(url, files, fields=None, token=None, retries=0):
    """POST /v1/plan: files {left, right, camera} or {cloud} (+ weights), fields {grippers, top_k}."""
    body, content_type = multipart(files, fields or {})
    return call(url, "/v1/plan", token, body, content_type, retries)


def main():
    parser = argparse.ArgumentParser(description="A client of graspcell serve (docs/serve.md).")
    parser.add_argument("--url", default="http://127.0.0.1:8470")
    parser.add_argument("--token-file", help="File whose first line is the bearer token")
    sub = parser.add_subparsers(dest="command", required=True)
    for name in ("health", "version", "grippers"):
        sub.add_parser(name)
    p = sub.add_parser("plan", help="POST /v1/plan")
    p.add_argument("--left")
    p.add_argument("--right")
    p.add_argument("--camera")
    p.add_argument("--cloud")
    p.add_argument("--weights")
    p.add_argument("--grippers", help="Comma-separated gripper names")
    p.add_argument("--top-k", type=int)
    p.add_argument("--retries", type=int, default=3, help="Retries of a 429")
    args = parser.parse_args()
    token = None
    if args.token_file:
        with open(args.token_file) as f:
            token = f.readline().rstrip()
    try:
        if args.command != "plan":
            answer = call(args.url, "/v1/" + args.command, token)
        else:
            pair = (args.left, args.right, args.camera)
            given = [x is not None for x in pair]
            if (args.cloud is not None and any(given)) or (args.cloud is None and not all(given)):
                parser.error("plan needs --left, --right and --camera, or --cloud")
            files = {"cloud": args.cloud} if args.cloud else dict(zip(("left", "right", "camera"), pair))
            if args.weights:
                files["weights"] = args.weights
            fields = {k: v for k, v in (("grippers", args.grippers), ("top_k", args.top_k)) if v is not None}
            answer = plan(args.url, files, fields, token, args.retries)
    except ServeError as e:
        print(f"serve_client: {e}", file=sys.stderr)
        return 1
    except urllib.error.URLError as e:
        print(f"serve_client: no answer from {args.url}: {e.reason}", file=sys.stderr)
        return 1
    json.dump(answer, sys.stdout)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
