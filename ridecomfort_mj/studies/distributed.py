"""The Dask backend of the study runner: TLS settings, scheduler checks, a run on a cluster.

:func:`ridecomfort_mj.studies.runner.run_study` hands its runs here for
``backend="dask"``; this module knows nothing about studies (it runs a picklable task on
a list of argument tuples and hands each result back), so the runner imports it and never
the other way round.

Distributed trust (docs/studies.md): a Dask scheduler can run code in every client and
worker (results come back pickled), so only connect to a scheduler you trust, over TLS.
The security object (default :func:`config_security`, from the Dask config that
:func:`configure_tls` fills from ``--tls-ca/--tls-cert/--tls-key`` or a Dask config file)
is handed to the client and to a local cluster; a plaintext ``tcp://`` scheduler on a
non-loopback address raises :class:`InsecureSchedulerWarning`; TLS credentials with a
``tcp://`` address are refused (:func:`check_scheduler_security`). The local cluster
listens on 127.0.0.1 only. A remote scheduler is probed first under one deadline
(:func:`probe_scheduler`), so a silent or foreign peer fails in seconds.

Dask, distributed and PyYAML are optional (the ``dask`` extra) and imported only when
used.
"""

from __future__ import annotations

import dataclasses
import ipaddress
import os
import threading
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from ridecomfort_mj.errors import ParameterError, StudyInputError
from ridecomfort_mj.io import inputs
from ridecomfort_mj.settings import setting


class InsecureSchedulerWarning(UserWarning):
    """A Dask scheduler is reached in plaintext over a non-loopback address."""


LOOPBACK_NAMES = frozenset(("localhost", "ip6-localhost", "ip6-loopback"))


def scheduler_host(address: str) -> str:
    """The host part of ``tcp://HOST:PORT`` / ``tls://[::1]:PORT``.

    Parameters
    ----------
    address : str
        A Dask scheduler address (the scheme is optional; IPv6 hosts in brackets).

    Returns
    -------
    str
        The host, without port and brackets.

    Examples
    --------
    >>> scheduler_host("tcp://10.0.0.5:8786"), scheduler_host("tls://[::1]:8786")
    ('10.0.0.5', '::1')
    """
    rest = address.split("://", 1)[-1]
    if rest.startswith("["):
        return rest[1 : rest.index("]")] if "]" in rest else rest[1:]
    return rest.rsplit(":", 1)[0] if ":" in rest else rest


def is_loopback(host: str) -> bool:
    """True for 127.0.0.0/8, ::1 and the loopback names.

    Parameters
    ----------
    host : str
        A host name or IP address.

    Returns
    -------
    bool
        True when traffic to `host` never leaves the machine (no TLS needed).

    Examples
    --------
    >>> [is_loopback(h) for h in ("127.3.2.1", "::1", "LOCALHOST", "10.0.0.5", "example.org")]
    [True, True, True, False, False]
    """
    if host.lower() in LOOPBACK_NAMES:
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def tls_config(
    tls_ca: str | os.PathLike | None = None,
    tls_cert: str | os.PathLike | None = None,
    tls_key: str | os.PathLike | None = None,
    config_file: str | os.PathLike | None = None,
) -> dict:
    """The Dask config (nested dict) for TLS from three PEM files or a Dask config file.

    Parameters
    ----------
    tls_ca, tls_cert, tls_key : path, optional
        CA certificate, this side's certificate and its private key (PEM). All three
        together: a TLS client checks the scheduler (CA) and is checked by it (its
        certificate). The same certificate serves a local cluster's scheduler and workers.
    config_file : path, optional
        A Dask YAML config file (``distributed.comm.tls.*``,
        ``distributed.comm.require-encryption``), used instead of the three files.

    Returns
    -------
    dict
        Empty when nothing is given.

    Examples
    --------
    Nothing asked, no TLS; one PEM file alone is refused before any run:

    >>> tls_config()
    {}
    >>> tls_config(tls_ca="ca.pem")
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.StudyInputError: TLS needs --tls-ca, --tls-cert and --tls-key together...

    Raises
    ------
    StudyInputError
        Some but not all of the three files, a missing file, both ways at once, or a
        config file that is not a YAML mapping.
    """
    files = {"--tls-ca": tls_ca, "--tls-cert": tls_cert, "--tls-key": tls_key}
    given = {k: v for k, v in files.items() if v is not None}
    if given and config_file is not None:
        raise StudyInputError(
            "give either --tls-ca/--tls-cert/--tls-key or --dask-config, not both"
        )
    if given and len(given) != 3:
        missing = ", ".join(k for k in files if k not in given)
        raise StudyInputError(
            f"TLS needs --tls-ca, --tls-cert and --tls-key together; missing {missing}"
        )
    for k, v in [*given.items(), *([("--dask-config", config_file)] if config_file else [])]:
        try:
            inputs.regular_file(v, k, inputs.MAX_SMALL_FILE_BYTES)
        except ParameterError as exc:
            raise StudyInputError(str(exc)) from None
    if given:
        ca, cert, key = (str(Path(v).resolve()) for v in given.values())  # all three, in order
        check_pem(ca, cert, key)
        pair = {"cert": cert, "key": key}
        return {
            "distributed": {
                "comm": {
                    "require-encryption": True,
                    "default-scheme": "tls",
                    "tls": {
                        "ca-file": ca,
                        "client": dict(pair),
                        "scheduler": dict(pair),
                        "worker": dict(pair),
                    },
                }
            }
        }
    if config_file is not None:
        import yaml

        try:
            text = inputs.read_text(config_file, "--dask-config", inputs.MAX_SMALL_FILE_BYTES)
            loaded = yaml.safe_load(text) or {}
        except yaml.YAMLError as exc:
            raise StudyInputError(
                f"--dask-config {config_file}: not a readable YAML file ({exc})"
            ) from None
        if not isinstance(loaded, dict):
            raise StudyInputError(f"--dask-config {config_file}: expected a YAML mapping")
        return loaded
    return {}


def check_pem(ca: str, cert: str, key: str) -> None:
    """Load the three TLS files as Python's ssl module will (StudyInputError naming the file).

    A file that is not PEM (or a key that does not match its certificate) fails here,
    before any run, and not as an ``SSLError`` in the middle of connecting.
    """
    import ssl

    ctx = ssl.SSLContext(ssl.PROTOCOL_TLS_CLIENT)
    try:
        ctx.load_verify_locations(cafile=ca)
    except (ssl.SSLError, OSError, ValueError) as exc:
        raise StudyInputError(
            f"--tls-ca {ca}: not a PEM CA certificate ({' '.join(str(exc).split())})"
        ) from None
    try:
        ctx.load_cert_chain(cert, key)
    except (ssl.SSLError, OSError, ValueError) as exc:
        raise StudyInputError(
            f"--tls-cert {cert} / --tls-key {key}: not a PEM certificate and its private key "
            f"({' '.join(str(exc).split())})"
        ) from None


def configure_tls(**kwargs) -> bool:
    """Apply :func:`tls_config` (same keywords) to the process's Dask config; True if TLS is
    now required. Every later Dask client and local cluster of :func:`run_study` uses it."""
    import dask.config

    cfg = tls_config(**kwargs)
    if cfg:
        dask.config.update(dask.config.config, cfg, priority="new")
    return bool(dask.config.get("distributed.comm.require-encryption", False))


def config_security():
    """``distributed.security.Security`` from the Dask config if it asks for TLS, else None."""
    import dask.config

    if not (
        dask.config.get("distributed.comm.require-encryption", False)
        or dask.config.get("distributed.comm.tls.ca-file", None)
    ):
        return None
    from distributed.security import Security

    return Security()


def check_scheduler_security(scheduler: str | None, security) -> None:
    """Refuse TLS credentials with a plaintext address, a ``tls://`` address without them;
    warn on plaintext off loopback."""
    if scheduler is None:
        return
    tls = security is not None and getattr(security, "require_encryption", False)
    if scheduler.startswith("tls://") and not tls:
        raise StudyInputError(
            f"the scheduler address {scheduler!r} is TLS but no certificates were given; "
            f"pass --tls-ca, --tls-cert and --tls-key (or --dask-config with "
            f"distributed.comm.tls settings)"
        )
    if scheduler.startswith("tcp://"):
        if tls:
            raise StudyInputError(
                f"TLS credentials were given but the scheduler address "
                f"{scheduler!r} is plaintext; use tls://HOST:PORT"
            )
        host = scheduler_host(scheduler)
        if not is_loopback(host):
            warnings.warn(
                f"INSECURE: scheduler {scheduler} is reached in plaintext over the network; "
                f"a scheduler (or anyone on the path) can run code in this process, since Dask "
                f"unpickles what comes back. Use tls:// with --tls-ca/--tls-cert/--tls-key "
                f"(docs/studies.md)",
                InsecureSchedulerWarning,
                stacklevel=3,
            )


#: Longest wait for a Dask scheduler to connect and answer [s]. assumed: a scheduler
#: answers its identity call within milliseconds on a LAN and within a second over a TLS
#: handshake on a slow link; a peer that has not answered in 5 s is not a Dask scheduler
#: (an HTTP server, a port that accepts and stays silent) or not reachable.
SCHEDULER_TIMEOUT = 5.0


def probe_scheduler(address: str, security=None, timeout: float | None = None) -> dict:
    """Connect to the Dask scheduler at `address` and ask its identity, within `timeout`.

    Distributed's own connect bounds the TCP connect but not the handshake that follows,
    so a peer that accepts and stays silent holds the client forever, and one that sends
    something else (an HTTP reply) is read as a frame length (an allocation of exabytes).
    This runs the same handshake and one ``identity`` call under one deadline.

    Returns
    -------
    dict
        The scheduler's identity (``type``, ``id``, ``address``, ``workers`` ...).

    Raises
    ------
    StudyInputError
        No answer within `timeout` [s] (default :data:`SCHEDULER_TIMEOUT`), the connection
        is refused, or the peer does not speak the Dask protocol (or is not a scheduler).
    """
    import asyncio

    from distributed.comm import connect
    from distributed.core import send_recv

    timeout = SCHEDULER_TIMEOUT if timeout is None else float(timeout)
    args = security.get_connection_args("client") if security is not None else {}

    async def identity():
        comm = await connect(address, timeout=timeout, **args)
        try:
            return await send_recv(comm, op="identity")
        finally:
            comm.abort()

    box: dict = {}

    def target():  # a thread of its own, so it works whether or not a loop is running
        try:
            box["value"] = asyncio.run(asyncio.wait_for(identity(), timeout))
        except BaseException as exc:  # handed to the caller below
            box["error"] = exc

    th = threading.Thread(target=target, name="ridecomfort-probe-scheduler", daemon=True)
    th.start()
    th.join(timeout + 5.0)  # wait_for ends it; the margin only guards a stuck loop
    exc = box.get("error")
    if th.is_alive() or isinstance(exc, (TimeoutError, asyncio.TimeoutError)):
        raise StudyInputError(
            f"--scheduler {address}: no Dask scheduler answered within {timeout:g} s (is "
            f"the address right, and is it a Dask scheduler, not another service?)"
        )
    if exc is not None:
        why = f"{type(exc).__name__}: {exc}"
        if isinstance(exc, MemoryError):
            why = "its reply is not a Dask message"
        raise StudyInputError(
            f"--scheduler {address}: not reachable as a Dask scheduler ({' '.join(why.split())})"
        )
    info = box.get("value")
    if not isinstance(info, dict) or info.get("type") != "Scheduler":
        raise StudyInputError(
            f"--scheduler {address}: the peer answered but is not a Dask scheduler "
            f"(identity {str(info)[:80]!r})"
        )
    return info


def run_dask(
    task: Callable[..., tuple],
    jobs: Sequence[tuple[str, tuple]],
    finish: Callable[..., Any],
    *,
    n_local: int,
    scheduler: str | None = None,
    security=None,
    code_check: tuple[Callable[[], str], str] | None = None,
) -> int:
    """Run ``task(*args)`` for every ``(key, args)`` of `jobs` on a Dask cluster.

    Parameters
    ----------
    task : callable
        Module-level (picklable) function; what it returns is handed to ``finish(*value)``.
    jobs : sequence of (str, tuple)
        Each task's Dask key (unique) and its arguments.
    finish : callable
        Called in this process once per task, in the order the tasks finish.
    n_local : int
        Workers of the :class:`distributed.LocalCluster` started on loopback when
        `scheduler` is None (one process, one thread each); closed at the end.
    scheduler : str, optional
        ``tcp://HOST:PORT`` or ``tls://HOST:PORT`` of a running scheduler (probed first,
        :func:`probe_scheduler`).
    security : distributed.security.Security, optional
        TLS for the client and the local cluster.
    code_check : (callable, str), optional
        ``(fn, expected)``: before submitting, ``fn()`` runs on every worker and must
        return `expected` (the caller's code version), otherwise StudyInputError.

    Returns
    -------
    int
        Number of workers of the cluster.

    Raises
    ------
    StudyInputError
        Dask is not installed, the cluster has no workers, a worker runs other code, or
        the scheduler does not answer (:func:`probe_scheduler`).
    """
    try:
        from distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise StudyInputError(
            "backend 'dask' needs the optional Dask extra: "
            "pip install 'ridecomfort_mj[dask]' (or use backend "
            "'processes' or 'serial')"
        ) from None

    sec = {"security": security} if security is not None else {}
    cluster = None
    if scheduler is None:
        tls = security is not None and security.require_encryption
        cluster = LocalCluster(
            n_workers=n_local,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            protocol="tls://" if tls else "tcp://",
            **sec,
        )
        client = Client(cluster, **sec)
    else:
        probe_scheduler(scheduler, security)
        client = Client(scheduler, timeout=SCHEDULER_TIMEOUT, **sec)
    try:
        nthreads = client.nthreads()
        if not nthreads:
            raise StudyInputError(f"the Dask cluster at {client.scheduler.address} has no workers")
        if code_check is not None:
            fn, expected = code_check
            bad = {w: v for w, v in client.run(fn).items() if v != expected}
            if bad:
                raise StudyInputError(
                    f"Dask workers run other ridecomfort_mj code than this process "
                    f"({expected}): {bad}; install the same version on every worker"
                )
        futs = [client.submit(task, *args, pure=False, key=key) for key, args in jobs]
        try:
            for f in as_completed(futs):
                finish(*f.result())
        except BaseException:
            client.cancel(futs)
            raise
        return len(nthreads)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


@dataclasses.dataclass(frozen=True)
class ExecutorOptions:
    """Where a batch of runs goes: this process, local worker processes, a local Dask
    cluster or an existing Dask scheduler, with the TLS settings of the Dask backends
    (each field is the command-line option of its name).

    Examples
    --------
    >>> ExecutorOptions(workers=2).resolve()
    {'backend': 'processes', 'workers': 2, 'scheduler': None}
    >>> ExecutorOptions(serial=True, dask=True).resolve()  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ridecomfort_mj.errors.ParameterError: --serial runs in this process; do not combine it ...
    """

    scheduler: str | None = setting(
        None,
        metavar="tcp://HOST:PORT",
        exclusive="where",
        doc="run the batch on an existing Dask distributed scheduler",
    )
    serial: bool = setting(False, exclusive="where", doc="run the batch in this process")
    workers: int | None = setting(
        None, kind=int, lo=1, doc="local worker processes for the batch (default: all cores)"
    )
    dask: bool = setting(
        False,
        doc="a local Dask cluster on loopback with --workers processes instead of a process "
        "pool (needs the dask extra: pip install ridecomfort_mj[dask])",
    )
    tls_ca: str | None = setting(
        None,
        metavar="PEM",
        doc="CA certificate for TLS to the Dask scheduler (with --tls-cert, --tls-key; use a "
        "tls:// --scheduler). A scheduler can run code here: docs/studies.md",
    )
    tls_cert: str | None = setting(None, metavar="PEM", doc="this client's TLS certificate")
    tls_key: str | None = setting(None, metavar="PEM", doc="this client's TLS private key")
    dask_config: str | None = setting(
        None,
        metavar="YAML",
        doc="a Dask config file with distributed.comm.tls settings, instead of --tls-*",
    )

    def resolve(self) -> dict:
        """``{"backend", "workers", "scheduler"}`` (backend "serial", "processes" or
        "dask"), the TLS settings applied to the Dask config. A bad combination is a
        one-line ParameterError naming the options: --serial with --workers (other than 1)
        or --dask, --scheduler with --workers (the scheduler's own workers run the batch),
        an incomplete --tls-* triple."""
        if self.workers is not None and self.workers < 1:
            raise ParameterError(f"--workers must be >= 1, got {self.workers}")
        if self.serial and (self.workers not in (None, 1) or self.dask):
            raise ParameterError(
                "--serial runs in this process; do not combine it with --workers or --dask"
            )
        if self.scheduler and self.workers is not None:
            raise ParameterError(
                "--workers starts local worker processes; with --scheduler the scheduler's "
                "own workers run the batch: give one of them"
            )
        configure_tls(
            tls_ca=self.tls_ca,
            tls_cert=self.tls_cert,
            tls_key=self.tls_key,
            config_file=self.dask_config,
        )
        dask = self.scheduler or self.dask
        backend = "serial" if self.serial else "dask" if dask else "processes"
        return {"backend": backend, "workers": self.workers, "scheduler": self.scheduler}

    @property
    def chosen(self) -> bool:
        """True if any executor option was given (False: the command's own default)."""
        return bool(self.serial or self.dask or self.scheduler or self.workers)
