"""The messages between ``wbmp serve`` and its planner processes: bytes in frames.

A frame is two byte strings, ``head`` (a JSON object) and ``body`` (a request body or
an answer), sent in one write: ``!II`` (their lengths) then both. Each planner
has one end of a Unix socket pair; the server reads its end from the event loop
(:func:`recv_async`, the socket non-blocking: no thread per planner, no hand-over
between threads), the planner with blocking reads (:func:`recv_blocking`). Only
bytes cross: nothing is pickled.
"""

from __future__ import annotations

import asyncio
import socket
import struct

_LENGTHS = struct.Struct("!II")


def pack(head: bytes, body: bytes = b"") -> bytes:
    """One frame: the two lengths, ``head`` and ``body``."""
    return _LENGTHS.pack(len(head), len(body)) + head + body


def _split(buf: bytes) -> tuple[int, int]:
    return _LENGTHS.unpack(buf)


def _exact_blocking(sock: socket.socket, n: int) -> bytes:
    buf = bytearray()
    while len(buf) < n:
        chunk = sock.recv(n - len(buf))
        if not chunk:
            raise EOFError("the other end closed the socket")
        buf += chunk
    return bytes(buf)


def recv_blocking(sock: socket.socket) -> tuple[bytes, bytes]:
    """``(head, body)`` of the next frame (EOFError when the other end has closed)."""
    nh, nb = _split(_exact_blocking(sock, _LENGTHS.size))
    data = _exact_blocking(sock, nh + nb)
    return data[:nh], data[nh:]


async def _exact_async(loop, sock: socket.socket, n: int) -> bytes:
    buf = bytearray()
    while len(buf) < n:
        chunk = await loop.sock_recv(sock, n - len(buf))
        if not chunk:
            raise EOFError("the other end closed the socket")
        buf += chunk
    return bytes(buf)


async def recv_async(sock: socket.socket) -> tuple[bytes, bytes]:
    """``(head, body)`` of the next frame on a non-blocking socket, read in the event loop."""
    loop = asyncio.get_running_loop()
    nh, nb = _split(await _exact_async(loop, sock, _LENGTHS.size))
    data = await _exact_async(loop, sock, nh + nb)
    return data[:nh], data[nh:]
