"""``strainwave serve``: the browser designer (:mod:`strainwave.web`) on a local web server.

Bound to 127.0.0.1 unless ``--host`` says otherwise; it prints its address and serves until
interrupted. Starlette and uvicorn are imported here only, when the command runs.
"""

from __future__ import annotations

import socket
import sys
from pathlib import Path

from strainwave.cli.common import UsageError, design_argument, int_in


def register(subparsers) -> None:
    """Add ``serve`` to the ``strainwave`` parser."""
    p = subparsers.add_parser("serve", help="open the design in the browser designer (a local web page)")
    design_argument(p)
    p.add_argument("--port", type=int_in(0, 65535, "the TCP port range"), default=8765,
                   help="TCP port, 0 to 65535 (default 8765; 0 picks a free one)")
    p.add_argument("--host", default="127.0.0.1",
                   help="address to bind (default 127.0.0.1: this machine only)")
    p.add_argument("--out", type=Path, help="folder the page may save designs, reports and exports into")
    p.set_defaults(func=_cmd_serve)


def _cmd_serve(args) -> int:
    if args.out is not None and args.out.exists() and not args.out.is_dir():
        raise UsageError(f"--out {args.out} is a file; give a folder")
    if args.file is not None:
        from strainwave.design.files import load_design
        load_design(args.file)          # a bad file is one line and exit 2, before the server starts
    import uvicorn
    from strainwave.web.app import create_app
    app = create_app(args.file, args.out)
    try:
        sock = _listen(args.host, args.port)
    except OSError as exc:
        raise UsageError(f"cannot listen on {args.host}:{args.port}: {exc.strerror or exc}") from None
    host, port = sock.getsockname()[:2]
    shown = f"[{host}]" if ":" in host else host
    print(f"strainwave serve: designing {args.file or 'the paper example (examples/paper-90.toml)'} at "
          f"http://{shown}:{port}/  (Ctrl-C stops)", flush=True)
    server = uvicorn.Server(uvicorn.Config(app, log_level="warning", lifespan="on"))
    server.run(sockets=[sock])
    return 0


def _listen(host: str, port: int) -> socket.socket:
    """A listening TCP socket on host:port, made with the protocol named (IPPROTO_TCP).

    asyncio turns Nagle's algorithm off (TCP_NODELAY) only on connections whose socket says it is
    TCP; socket.create_server's says protocol 0, and then every answer's body waited for the
    browser's delayed acknowledgement of its headers: about 40 ms added to each update.
    """
    family, kind, proto, _name, address = socket.getaddrinfo(
        host, port, type=socket.SOCK_STREAM, proto=socket.IPPROTO_TCP, flags=socket.AI_PASSIVE)[0]
    sock = socket.socket(family, kind, proto)
    try:
        if hasattr(socket, "SO_REUSEADDR") and sys.platform != "win32":
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind(address)
        sock.listen()
    except OSError:
        sock.close()
        raise
    return sock
