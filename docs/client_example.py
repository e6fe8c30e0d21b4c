#!/usr/bin/env python3
"""Drive `nnm serve` from a script with nothing but Python's standard library: post a modes request, follow the job
over the WebSocket (state, progress, each generator point, end), then fetch the result. docs/api.md has the API.

    python3 docs/client_example.py [--url http://127.0.0.1:8080] [--model david_arm] [--preset "candidate 1"]
"""
import argparse
import base64
import json
import os
import socket
import struct
import sys
import urllib.error
import urllib.parse
import urllib.request


def rest(url, method="GET", body=None):
    """One REST call; returns (status, parsed JSON). Error answers carry {"error": {"code", "message", "field"}}."""
    data = None if body is None else json.dumps(body).encode()
    request = urllib.request.Request(url, data=data, method=method, headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(request, timeout=60) as answer:
            return answer.status, json.load(answer)
    except urllib.error.HTTPError as error:
        return error.code, json.load(error)


class WebSocket:
    """The smallest client of RFC 6455 that /ws needs: text messages out (masked), text and binary messages in."""

    def __init__(self, base_url):
        parts = urllib.parse.urlsplit(base_url)
        self.sock = socket.create_connection((parts.hostname, parts.port or 80), timeout=60)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall((f"GET /ws HTTP/1.1\r\nHost: {parts.netloc}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                           f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n").encode())
        header = b""
        while b"\r\n\r\n" not in header:
            header += self.sock.recv(1)
        if b" 101 " not in header.split(b"\r\n", 1)[0]:
            raise RuntimeError("WebSocket handshake refused: " + header.decode(errors="replace"))

    def send(self, message):
        payload = json.dumps(message).encode()
        mask = os.urandom(4)
        length = len(payload)
        head = bytes([0x81]) + (bytes([0x80 | length]) if length < 126 else bytes([0x80 | 126]) + struct.pack(">H", length))
        self.sock.sendall(head + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))

    def _exact(self, n):
        data = b""
        while len(data) < n:
            chunk = self.sock.recv(n - len(data))
            if not chunk:
                raise ConnectionError("the server closed the WebSocket")
            data += chunk
        return data

    def receive(self):
        """The next message: a dict for text (JSON), bytes for a binary pose frame. Answers pings; ends on close."""
        while True:
            first, second = self._exact(2)
            length = second & 0x7F
            if length == 126:
                length = struct.unpack(">H", self._exact(2))[0]
            elif length == 127:
                length = struct.unpack(">Q", self._exact(8))[0]
            payload = self._exact(length)
            opcode = first & 0x0F
            if opcode == 0x1:
                return json.loads(payload)
            if opcode == 0x2:
                return payload
            if opcode == 0x8:
                raise ConnectionError("the server closed the WebSocket")
            if opcode == 0x9:  # ping: answer with a masked pong carrying the same payload
                mask = os.urandom(4)
                self.sock.sendall(bytes([0x8A, 0x80 | length]) + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--url", default="http://127.0.0.1:8080")
    parser.add_argument("--model", default="david_arm")
    parser.add_argument("--preset", default="candidate 1")
    parser.add_argument("--generators", type=int, nargs="*", default=[1])
    parser.add_argument("--max-points", type=int, default=10)
    args = parser.parse_args()

    status, answer = rest(args.url + "/api/modes", "POST", {"model": args.model, "preset": args.preset,
                                                            "generators": args.generators, "max_points": args.max_points})
    if status not in (200, 202):
        print(f"refused ({status}): {answer['error']['message']}", file=sys.stderr)
        return 2
    job = answer["job"]
    print(f"job {job}: {answer['state']}{' (computed before)' if answer['cached'] else ''}")

    ws = WebSocket(args.url)
    ws.send({"type": "subscribe", "job": job})
    while True:
        message = ws.receive()
        if isinstance(message, bytes):
            continue  # pose frames come with simulations; a modes job sends none
        if message["type"] == "generator_point":
            point = message["point"]
            print(f"  generator {message['generator']}: E = {point['energy']:.4g} J, f = {point['frequency_hz']:.4f} Hz")
        elif message["type"] == "end":
            print(f"job {job}: {message['state']}")
            if message["state"] != "done":
                print(f"  {message['error']['message'] if message['error'] else 'no result'}", file=sys.stderr)
                return 1
            break

    status, result = rest(args.url + f"/api/results/{job}")
    for generator in result["generators"]:
        last = generator["points"][-1]
        print(f"generator {generator['index']}: {len(generator['points'])} points, stopped by {generator['stop_reason']}"
              f" at E = {last['energy']:.4g} J, period {last['period']:.6f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
