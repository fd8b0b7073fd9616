# Workers on other hosts: publish the Zenoh router on every interface of this host.
#   docker compose -f docker-compose.yml -f docker-compose.multihost.yml up
# It still admits only the passwords in $LF_CREDENTIALS_DIR/users.txt and enforces each role's access. Copy the
# role's file (worker.json5) to the other host and start its workers with
#   LF_ZENOH_CONFIG=worker.json5 linguafluid sim --task pendulum --connect tcp/<this-host>:7447
services:
  zenoh-router:
    ports: ["${LF_ZENOH_PORT:-7447}:${LF_ZENOH_PORT:-7447}"]
