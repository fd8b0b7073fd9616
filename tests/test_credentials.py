"""`linguafluid credentials`: the files it writes, the certificates in them and the access control built from them.
The bus refusing what they do not allow is tests/sim/test_bus_security.py's, between real processes."""

from __future__ import annotations

import base64
import json
import stat
from pathlib import Path

import pytest
from cryptography import x509
from cryptography.exceptions import InvalidSignature
from cryptography.x509.oid import ExtendedKeyUsageOID
from linguafluid.bus import access
from linguafluid.bus import credentials as creds


def _tls(path: Path) -> dict:
    return json.loads(path.read_text())["transport"]["link"]["tls"]


def _certificate(tls: dict, side: str) -> x509.Certificate:
    return x509.load_pem_x509_certificate(base64.b64decode(tls[f"{side}_certificate_base64"]))


def _usages(certificate: x509.Certificate) -> list:
    return list(certificate.extensions.get_extension_for_class(x509.ExtendedKeyUsage).value)


def test_every_file_is_private_and_every_certificate_chains_to_the_bus_ca(tmp_path: Path) -> None:
    directory = creds.write_credentials(tmp_path / "credentials")
    assert sorted(p.name for p in directory.iterdir()) == sorted(creds.credential_files())
    assert stat.S_IMODE(directory.stat().st_mode) == 0o700
    assert all(stat.S_IMODE(p.stat().st_mode) == 0o600 for p in directory.iterdir())
    authority = x509.load_pem_x509_certificate((directory / "ca.pem").read_bytes())
    router = _certificate(_tls(directory / "router.json5"), "listen")
    router.verify_directly_issued_by(authority)
    names = router.extensions.get_extension_for_class(x509.SubjectAlternativeName).value
    assert {"localhost", "zenoh-router"} <= set(names.get_values_for_type(x509.DNSName))
    assert "127.0.0.1" in {str(ip) for ip in names.get_values_for_type(x509.IPAddress)}
    assert _usages(router) == [ExtendedKeyUsageOID.SERVER_AUTH]
    for role in creds.ROLES:
        tls = _tls(directory / f"{role}.json5")
        client = _certificate(tls, "connect")
        client.verify_directly_issued_by(authority)
        assert _usages(client) == [ExtendedKeyUsageOID.CLIENT_AUTH]  # it cannot serve as the router
        assert client.subject.rfc4514_string() == f"CN={role}"
        assert base64.b64decode(tls["root_ca_certificate_base64"]) == (directory / "ca.pem").read_bytes()
        assert tls["enable_mtls"] is True and tls["verify_name_on_connect"] is True
    other = x509.load_pem_x509_certificate((creds.write_credentials(tmp_path / "other") / "ca.pem").read_bytes())
    with pytest.raises(InvalidSignature):  # a fresh CA each time: another bus's certificates do not chain to it
        router.verify_directly_issued_by(other)


def test_an_older_release_gains_tls_and_keeps_its_passwords(tmp_path: Path) -> None:
    directory = creds.write_credentials(tmp_path / "credentials")
    passwords = (directory / "users.txt").read_text()
    for name in ("router.json5", "ca.pem", "ca.key", "dashboard.key"):
        (directory / name).unlink()
    for role in creds.ROLES:  # as an older release wrote them: a password, no certificate
        config = json.loads((directory / f"{role}.json5").read_text())
        del config["transport"]["link"]
        (directory / f"{role}.json5").write_text(json.dumps(config))
    creds.ensure_credentials(directory)
    assert (directory / "users.txt").read_text() == passwords
    assert sorted(p.name for p in directory.iterdir()) == sorted(creds.credential_files())
    trainer = json.loads((directory / "trainer.json5").read_text())
    assert f"trainer:{trainer['transport']['auth']['usrpwd']['password']}\n" in passwords
    _certificate(trainer["transport"]["link"]["tls"], "connect").verify_directly_issued_by(
        x509.load_pem_x509_certificate((directory / "ca.pem").read_bytes())
    )


def test_a_worker_may_declare_only_its_own_keys_of_its_own_task(tmp_path: Path) -> None:
    directory = creds.write_credentials(tmp_path / "credentials")
    path = creds.add_worker(directory, "gpu-box-1", "burgers")
    config = json.loads(path.read_text())
    user = config["transport"]["auth"]["usrpwd"]
    assert path.name == "worker-gpu-box-1.json5" and user["user"] == "worker-gpu-box-1@burgers"
    assert creds.worker_identity(user["user"]) == ("burgers", "gpu-box-1")
    assert creds.worker_identity("worker") is None and creds.worker_identity("worker-old") is None
    assert f"worker-gpu-box-1@burgers:{user['password']}\n" in (directory / "users.txt").read_text()
    certificate = _certificate(config["transport"]["link"]["tls"], "connect")
    assert certificate.subject.rfc4514_string() == "CN=worker-gpu-box-1@burgers"
    acl = access.router_auth(str(directory / "users.txt"))["access_control"]
    rules = {rule["id"]: rule for rule in acl["rules"]}

    def sent_by(subject: str) -> list[dict]:
        grants = [rules[i] for policy in acl["policies"] if policy["subjects"] == [subject] for i in policy["rules"]]
        return [rule for rule in grants if "ingress" in rule["flows"]]

    sent = sent_by("worker-gpu-box-1@burgers")
    declared = [
        rule for rule in sent if {"declare_queryable", "reply", "put", "liveliness_token"} & set(rule["messages"])
    ]
    assert declared and {key for rule in declared for key in rule["key_exprs"]} == {
        "lf/sim/burgers/gpu-box-1",
        "lf/sim/burgers/gpu-box-1/**",
    }
    watched = [key for rule in sent if rule not in declared for key in rule["key_exprs"]]
    assert watched == ["lf/train/lease/*"]  # besides: whether the trainer holding its lease is up
    assert {"id": "worker-gpu-box-1@burgers", "usernames": ["worker-gpu-box-1@burgers"]} in acl["subjects"]
    over_tls = access.router_auth(str(directory / "users.txt"), certificates=True)["access_control"]
    name = "worker-gpu-box-1@burgers"  # over mutual TLS a subject is its user's password and certificate at once
    assert {"id": name, "usernames": [name], "cert_common_names": [name]} in over_tls["subjects"]
    # no role may declare a worker's token or answer its queries (a trainer's token is its lease's, on lf/train)
    assert "worker" not in creds.ROLES
    for role in creds.ROLES:
        declaring = [
            rule for rule in sent_by(role) if {"declare_queryable", "liveliness_token", "reply"} & set(rule["messages"])
        ]
        assert all(key.startswith("lf/train/") for rule in declaring for key in rule["key_exprs"]), role
    with pytest.raises(ValueError, match="worker"):
        creds.add_worker(directory, "a/b", "pendulum")
    with pytest.raises(ValueError, match="task"):
        creds.add_worker(directory, "gpu-box-1", "pendulum/*")
    again = creds.add_worker(directory, "gpu-box-1", "pendulum")  # again: a fresh password and task, one line
    lines = (directory / "users.txt").read_text().splitlines()
    assert [line.split(":")[0] for line in lines if "gpu-box-1" in line] == ["worker-gpu-box-1@pendulum"]
    assert json.loads(again.read_text())["transport"]["auth"]["usrpwd"]["password"] != user["password"]


def test_compose_workers_are_written_and_an_older_releases_shared_worker_is_removed(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    directory = creds.write_credentials(tmp_path / "credentials")
    users = creds.read_users(directory / "users.txt")
    assert {creds.worker_identity(user) for user in users} - {None} == {
        (task, name) for name, task in creds.compose_workers().items()
    }
    # as an older release left it: a shared worker user, a worker of no task, no health role
    (directory / "health.json5").unlink()
    (directory / "worker-sim-gym.json5").unlink()
    for old in ("worker", "worker-box"):
        (directory / f"{old}.json5").write_text("{}")
    text = (directory / "users.txt").read_text()
    (directory / "users.txt").write_text(text.replace("health:", "worker:") + "worker-box:secret\n")
    trainer = (directory / "trainer.json5").read_text()
    creds.ensure_credentials(directory)
    users = creds.read_users(directory / "users.txt")
    assert "worker" not in users and "worker-box" not in users and "health" in users
    assert not (directory / "worker.json5").exists() and not (directory / "worker-box.json5").exists()
    assert sorted(p.name for p in directory.iterdir()) == sorted(creds.credential_files())
    assert (directory / "trainer.json5").read_text() == trainer  # the others' passwords stay
    assert "removed worker:" in caplog.text and "removed worker-box:" in caplog.text


def test_a_bare_worker_name_is_one_line_naming_the_new_form(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    with pytest.raises(SystemExit) as exit_info:
        creds.main(["--dir", str(tmp_path / "credentials"), "--worker", "gpu-box-1"])
    assert exit_info.value.code == 2
    error = capsys.readouterr().err.strip().splitlines()[-1]
    assert "--worker gpu-box-1=TASK" in error
    assert not (tmp_path / "credentials").exists()  # refused before anything was written
    creds.main(["--dir", str(tmp_path / "credentials"), "--worker", "gpu-box-1=pendulum"])
    assert "worker gpu-box-1 of task pendulum" in capsys.readouterr().out


def test_router_host_reissues_only_the_routers_certificate(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    directory = creds.write_credentials(tmp_path / "credentials")
    trainer = (directory / "trainer.json5").read_text()
    creds.main(["--dir", str(directory), "--router-host", "bus.example.org", "--router-host", "10.1.2.3"])
    assert capsys.readouterr().out.strip() == f"export LF_CREDENTIALS_DIR={directory}"
    router = _certificate(_tls(directory / "router.json5"), "listen")
    names = router.extensions.get_extension_for_class(x509.SubjectAlternativeName).value
    assert "bus.example.org" in names.get_values_for_type(x509.DNSName)
    assert "10.1.2.3" in {str(ip) for ip in names.get_values_for_type(x509.IPAddress)}
    assert (directory / "trainer.json5").read_text() == trainer


def test_a_session_on_the_local_socket_is_its_user_there_only(tmp_path: Path) -> None:
    """`router --local-socket`: each user has a subject of its own on the unix socket, matched by password and link
    protocol (no certificate there), beside the certificate-bound one; each policy grants both the same rules."""
    directory = creds.write_credentials(tmp_path / "credentials")
    acl = access.router_auth(str(directory / "users.txt"), certificates=True, local_socket=True)["access_control"]
    subjects = {subject["id"]: subject for subject in acl["subjects"]}
    assert subjects["trainer@local"] == {
        "id": "trainer@local",
        "usernames": ["trainer"],
        "link_protocols": ["unixsock-stream"],
    }
    assert subjects["trainer"]["cert_common_names"] == ["trainer"] and "link_protocols" not in subjects["trainer"]
    assert all(
        policy["subjects"] == [policy["subjects"][0], policy["subjects"][0] + "@local"] for policy in acl["policies"]
    )
    plain = access.router_auth(str(directory / "users.txt"), certificates=True)["access_control"]
    assert not any(subject["id"].endswith("@local") for subject in plain["subjects"])  # no socket: no such subject
