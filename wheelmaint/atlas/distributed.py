"""The distributed build: measuring an atlas's points on local processes or a Dask cluster.

Moved from :mod:`wheelmaint.atlas.store` (issue 24), which still imports every public name.
"""

from __future__ import annotations

import ipaddress
import socket
import threading
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

from ..errors import InputError, ModelError
from .points import _measure_point


def _local_results(jobs: list, workers: int | None) -> Iterator[tuple]:
    """Results as they finish, on local worker processes (Ctrl-C stops the pool at once)."""
    from .._parallel import unordered_map

    yield from unordered_map(_measure_point, jobs, workers=workers)


#: Seconds every step of reaching a scheduler may take: the TCP connection, Dask's handshake, the
#: client's start. A port that accepts but does not speak Dask is given up after this.
SCHEDULER_TIMEOUT_S = 5.0


_SCHEDULER_SCHEMES = ("tcp", "tls")


@dataclass(frozen=True)
class TlsFiles:
    """The files of a TLS connection to a Dask scheduler: the CA that signed the scheduler's
    certificate, and this client's certificate and key (Dask's ``Security`` options)."""

    ca_file: Path
    cert: Path
    key: Path


def cluster_tls(
    scheduler: str | None,
    *,
    trust_scheduler: bool = False,
    ca_file: Path | None = None,
    cert: Path | None = None,
    key: Path | None = None,
) -> TlsFiles | None:
    """The TLS files of a build's connection to ``scheduler`` (None: plain tcp or local cores).

    Raises
    ------
    InputError
        When only some of the three files are given, or TLS files or ``trust_scheduler`` come without a
        ``scheduler`` (the ``atlas build`` options ``--tls-ca-file``, ``--tls-cert``, ``--tls-key``,
        ``--trust-scheduler``).
    """
    files = (ca_file, cert, key)
    tls = None
    if any(f is not None for f in files):
        if ca_file is None or cert is None or key is None:
            raise InputError("TLS needs all three of --tls-ca-file, --tls-cert and --tls-key")
        tls = TlsFiles(ca_file, cert, key)
    if scheduler is None and (tls is not None or trust_scheduler):
        raise InputError("--trust-scheduler and --tls-* go with --scheduler")
    return tls


def check_scheduler_address(scheduler: str, *, trust_scheduler: bool = False) -> tuple[str, str, int]:
    """The (scheme, host, port) of a ``tcp://HOST:PORT`` or ``tls://HOST:PORT`` address.

    A malformed or unsupported address is an :class:`InputError`. So is a host that is not this
    machine (a loopback address) unless ``trust_scheduler``: Dask unpickles what a scheduler sends
    back, so a scheduler and its workers can run code on this machine.
    """
    try:
        address = urlsplit(scheduler)
        host, port = address.hostname, address.port
    except ValueError as exc:
        raise InputError(f"--scheduler {scheduler!r} is not an address like tcp://HOST:PORT ({exc})") from None
    if address.scheme not in _SCHEDULER_SCHEMES:
        raise InputError(
            f"--scheduler {scheduler!r}: unsupported transport "
            f"{(address.scheme + '://') if address.scheme else '(none)'}; give tcp://HOST:PORT, or tls://HOST:PORT "
            "with --tls-ca-file, --tls-cert and --tls-key"
        )
    if not host or port is None or address.path not in ("", "/") or address.query or address.fragment:
        raise InputError(f"--scheduler {scheduler!r} is not an address like {address.scheme}://HOST:PORT")
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    except (OSError, UnicodeError) as exc:
        raise InputError(f"--scheduler {scheduler!r}: cannot resolve {host} ({exc})") from None
    loopback = all(ipaddress.ip_address(str(info[4][0]).split("%")[0]).is_loopback for info in infos)
    if not loopback and not trust_scheduler:
        raise InputError(
            f"--scheduler {host} is not this machine: a Dask scheduler and its workers can run code here (results "
            "are unpickled), so only loopback is accepted; give --trust-scheduler if you trust it"
        )
    return address.scheme, host, port


def _scheduler_client(scheduler: str, trust_scheduler: bool, tls: TlsFiles | None):
    """A connected Dask client, every handshake bounded by :data:`SCHEDULER_TIMEOUT_S` (InputError if
    the address is bad, nothing answers, or what answers is not a Dask scheduler)."""
    scheme, host, port = check_scheduler_address(scheduler, trust_scheduler=trust_scheduler)
    if scheme == "tls" and tls is None:
        raise InputError(
            f"--scheduler {scheduler}: a tls:// scheduler needs --tls-ca-file, --tls-cert and --tls-key (the CA "
            "that signed the scheduler's certificate, and this client's certificate and key)"
        )
    if scheme == "tcp" and tls is not None:
        raise InputError(f"--scheduler {scheduler}: the --tls-* options need a tls:// address")
    if tls is not None:
        for what, file in (("--tls-ca-file", tls.ca_file), ("--tls-cert", tls.cert), ("--tls-key", tls.key)):
            if not Path(file).is_file():
                raise InputError(f"{file}: {what} not found")
    try:
        import dask
        from distributed import Client
        from distributed.security import Security
    except ImportError:
        raise InputError("--scheduler needs Dask: pip install 'wheelmaint[cluster]'") from None
    try:
        socket.create_connection((host, port), timeout=SCHEDULER_TIMEOUT_S).close()
    except OSError as exc:
        raise InputError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
    security = None
    if tls is not None:
        security = Security(
            tls_ca_file=str(tls.ca_file),
            tls_client_cert=str(tls.cert),
            tls_client_key=str(tls.key),
            require_encryption=True,
        )
    timeout = f"{SCHEDULER_TIMEOUT_S:g}s"
    config = {"distributed.comm.timeouts.connect": timeout}  # bounds the TCP connection and Dask's handshake
    outcome: dict[str, Any] = {}

    def connect() -> None:
        try:
            with dask.config.set(config):
                outcome["client"] = Client(scheduler, timeout=timeout, security=security)
        except Exception as exc:  # noqa: BLE001 - distributed raises OSError, TimeoutError, CommClosedError ...
            outcome["error"] = exc

    # Dask's own timeouts do not bound every step of its handshake (a port that accepts and stays silent
    # held it for more than 90 s): the client is made in a thread that is given up after the deadline
    connecting = threading.Thread(target=connect, daemon=True, name="wheelmaint-scheduler-connect")
    connecting.start()
    connecting.join(2 * SCHEDULER_TIMEOUT_S)
    if "client" in outcome:
        return outcome["client"]
    failure = outcome.get("error")
    detail = (" ".join(str(failure).split())[:200] or type(failure).__name__) if failure is not None else "no answer"
    raise InputError(
        f"cannot connect to a Dask scheduler at {scheduler} within {2 * SCHEDULER_TIMEOUT_S:g} s ({detail}); "
        "is it a Dask scheduler?"
    )


def _dask_results(jobs: list, client, scheduler: str | None) -> Iterator[tuple]:
    """Results as they finish, on an existing Dask distributed cluster."""
    from distributed import as_completed

    futures = client.map(_measure_point, jobs, pure=False)
    try:
        for future in as_completed(futures):
            yield future.result()
    except (OSError, TimeoutError) as exc:  # the cluster went away mid-run
        raise ModelError(f"lost the Dask cluster at {scheduler} mid-run ({exc}); finished points are kept") from None
    except Exception as exc:  # noqa: BLE001 - distributed wraps worker deaths in its own types
        if type(exc).__module__.startswith("distributed"):
            raise ModelError(
                f"the Dask cluster at {scheduler} failed mid-run ({type(exc).__name__}: {exc}); "
                "finished points are kept"
            ) from None
        raise
    finally:
        client.cancel(futures)
