"""The bus's own certificate authority: a CA, the router's server certificate and one client certificate per role
(or per worker), for mutual TLS on Zenoh's `tls/` links.

Keys are ECDSA P-256 in PKCS#8 PEM, which Zenoh's rustls reads. A server certificate may only serve (extended key
usage serverAuth) and a client certificate may only connect (clientAuth), so no role's certificate can pose as the
router even to a session that skips the name check. `tls_section` is the Zenoh config's `transport/link/tls` with the
PEMs inline (`*_base64`), so a role's config file is the one thing a process needs, on any host or in any container.
"""

from __future__ import annotations

import base64
import datetime
import ipaddress
import socket
from dataclasses import dataclass
from typing import Any

from cryptography import x509
from cryptography.hazmat.primitives import hashes, serialization
from cryptography.hazmat.primitives.asymmetric import ec
from cryptography.x509.oid import ExtendedKeyUsageOID, NameOID

CA_NAME = "LinguaFluid bus CA"
CA_DAYS = 3650
LEAF_DAYS = 825  # the longest a leaf certificate is commonly trusted for
# The names a router is reached by unless told more: this host (the native stack maps service names to 127.0.0.1),
# and the router's service name in docker-compose.yml.
ROUTER_NAMES = ("localhost", "127.0.0.1", "::1", "zenoh-router")


@dataclass(frozen=True)
class Pair:
    """A private key and its certificate, both PEM bytes."""

    key: bytes
    certificate: bytes


def new_authority(name: str = CA_NAME) -> Pair:
    key = ec.generate_private_key(ec.SECP256R1())
    subject = x509.Name([x509.NameAttribute(NameOID.COMMON_NAME, name)])
    builder = (
        _validity(x509.CertificateBuilder(), CA_DAYS)
        .subject_name(subject)
        .issuer_name(subject)
        .public_key(key.public_key())
        .add_extension(x509.BasicConstraints(ca=True, path_length=0), critical=True)
        .add_extension(_key_usage(signs_certificates=True), critical=True)
        .add_extension(x509.SubjectKeyIdentifier.from_public_key(key.public_key()), critical=False)
    )
    return Pair(_key_pem(key), _certificate_pem(builder.sign(key, hashes.SHA256())))


def issue(authority: Pair, name: str, *, server_names: list[str] | None = None) -> Pair:
    """A certificate for `name` signed by `authority`: a server's for `server_names` (DNS names or IP addresses) when
    given, else a client's."""
    authority_key = serialization.load_pem_private_key(authority.key, password=None)
    if not isinstance(authority_key, ec.EllipticCurvePrivateKey):
        raise ValueError(
            f"the authority's key is a {type(authority_key).__name__}, not the elliptic-curve key it makes"
        )
    authority_certificate = x509.load_pem_x509_certificate(authority.certificate)
    key = ec.generate_private_key(ec.SECP256R1())
    usage = ExtendedKeyUsageOID.SERVER_AUTH if server_names else ExtendedKeyUsageOID.CLIENT_AUTH
    builder = (
        _validity(x509.CertificateBuilder(), LEAF_DAYS)
        .subject_name(x509.Name([x509.NameAttribute(NameOID.COMMON_NAME, name)]))
        .issuer_name(authority_certificate.subject)
        .public_key(key.public_key())
        .add_extension(x509.BasicConstraints(ca=False, path_length=None), critical=True)
        .add_extension(_key_usage(signs_certificates=False), critical=True)
        .add_extension(x509.ExtendedKeyUsage([usage]), critical=False)
        .add_extension(x509.AuthorityKeyIdentifier.from_issuer_public_key(authority_key.public_key()), critical=False)
    )
    if server_names:
        builder = builder.add_extension(x509.SubjectAlternativeName([_general_name(n) for n in server_names]), False)
    return Pair(_key_pem(key), _certificate_pem(builder.sign(authority_key, hashes.SHA256())))


def router_names(extra: list[str] | None = None) -> list[str]:
    """The names the router's certificate is valid for: ROUTER_NAMES, this host's names and `extra`, once each."""
    names = [*ROUTER_NAMES, socket.gethostname(), socket.getfqdn(), *(extra or [])]
    return list(dict.fromkeys(name for name in names if name))


def tls_section(authority_certificate: bytes, pair: Pair, *, server: bool) -> dict[str, Any]:
    """Zenoh's `transport/link/tls` for a session that trusts only `authority_certificate` and presents `pair`:
    on the listening side of a router (`server`), which then requires a client certificate, or the connecting one."""
    side = "listen" if server else "connect"
    return {
        "root_ca_certificate_base64": _base64(authority_certificate),
        f"{side}_private_key_base64": _base64(pair.key),
        f"{side}_certificate_base64": _base64(pair.certificate),
        "enable_mtls": True,
        "verify_name_on_connect": True,
    }


def common_name(certificate: bytes) -> str:
    """The subject's common name of a PEM certificate."""
    subject = x509.load_pem_x509_certificate(certificate).subject
    return str(subject.get_attributes_for_oid(NameOID.COMMON_NAME)[0].value)


def _validity(builder: x509.CertificateBuilder, days: int) -> x509.CertificateBuilder:
    now = datetime.datetime.now(datetime.UTC)
    return (
        builder.serial_number(x509.random_serial_number())
        .not_valid_before(now - datetime.timedelta(minutes=5))  # a peer whose clock is a little behind
        .not_valid_after(now + datetime.timedelta(days=days))
    )


def _key_usage(*, signs_certificates: bool) -> x509.KeyUsage:
    return x509.KeyUsage(
        digital_signature=True,
        key_cert_sign=signs_certificates,
        crl_sign=signs_certificates,
        content_commitment=False,
        key_encipherment=False,
        data_encipherment=False,
        key_agreement=False,
        encipher_only=False,
        decipher_only=False,
    )


def _general_name(name: str) -> x509.GeneralName:
    try:
        return x509.IPAddress(ipaddress.ip_address(name))
    except ValueError:
        return x509.DNSName(name)


def _key_pem(key: ec.EllipticCurvePrivateKey) -> bytes:
    encoding, pkcs8 = serialization.Encoding.PEM, serialization.PrivateFormat.PKCS8
    return key.private_bytes(encoding, pkcs8, serialization.NoEncryption())


def _certificate_pem(certificate: x509.Certificate) -> bytes:
    return certificate.public_bytes(serialization.Encoding.PEM)


def _base64(pem: bytes) -> str:
    return base64.b64encode(pem).decode("ascii")
