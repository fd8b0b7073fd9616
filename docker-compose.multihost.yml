# Workers on other hosts: publish the Zenoh router on every interface of this host.
#   linguafluid credentials --router-host <this-host>     # the router's certificate, valid for that name too
#   docker compose -f docker-compose.yml -f docker-compose.multihost.yml up
# It still admits only sessions with a certificate from $LF_CREDENTIALS_DIR's CA and a password from its users.txt,
# over mutual TLS, and enforces each role's access. Give each worker on another host credentials of its own,
# allowed only its own name's keys of its one task, and copy its one file there:
#   linguafluid credentials --worker gpu-box-1=pendulum   # writes worker-gpu-box-1.json5; restart the router
#   LF_ZENOH_CONFIG=worker-gpu-box-1.json5 linguafluid sim --task pendulum --connect tls/<this-host>:7447
services:
  zenoh-router:
    ports: ["${LF_ZENOH_PORT:-7447}:${LF_ZENOH_PORT:-7447}"]
