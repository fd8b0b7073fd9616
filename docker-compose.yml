# The LinguaFluid stack. `docker compose up` runs it in containers; `linguafluid up` (make run) runs the same
# services natively as processes, reading this file: service names resolve to loopback, ports as written here.
#
#   docker compose up                          # router, embedder, workers, a pendulum training run, and the
#                                              # live dashboard on http://localhost:8200
#   (more workers of a task: `linguafluid up --scale sim-pendulum=4`, which gives each replica credentials of its
#   own; compose mounts one secret into every replica of a service, and two workers cannot share a name)
#   docker compose up --scale embedder=2       # two embedder replicas: the trainer fails over between them
#   docker compose --profile tools up          # plus TensorBoard on http://localhost:6006
#   LF_TASK=cylinder docker compose --profile cylinder up   # the LBM cylinder task (likewise burgers)
#   LF_TASK=my-task LF_ENV_ID=Acrobot-v1 docker compose --profile gym up   # any Gymnasium id on the generic
#                                              # worker, trained with configs/my-task.yaml (the trainer reads
#                                              # ${LF_CONFIG_DIR:-configs}/${LF_TASK}.yaml; `linguafluid up
#                                              # --config FILE` sets the three for FILE)
#   docker compose -f docker-compose.yml -f docker-compose.gpu.yml up   # embedder and trainer on a GPU
#   docker compose -f docker-compose.yml -f docker-compose.multihost.yml up   # router reachable by other hosts
#
# Credentials first: `eval "$(linguafluid credentials)"` writes Zenoh passwords and TLS certificates per role and
# per worker service below (from a CA of its own), an embedder key and a dashboard key once (`linguafluid up` does
# it itself) and exports LF_CREDENTIALS_DIR. They reach the services as compose secrets (files under /run/secrets), never on a command
# line. The bus is mutual TLS (tls/ endpoints): the router admits only sessions with a certificate from that CA and
# a password from users.txt, and enforces each role's access (a worker's: its own name's keys of its own task); the
# embedder requires its key, the dashboard its own
# (open /?key=<it> once). Ports are published on 127.0.0.1 only; Zenoh's not at all.


# Each worker service joins with credentials of its own (worker-<service>.json5: its name, bound to its task) and
# takes its name from them; its healthcheck joins as the health role, which cannot declare a worker.
x-sim: &sim
  build: {context: ., dockerfile: services/sim/Dockerfile}
  image: linguafluid-sim
  depends_on:
    zenoh-router: {condition: service_healthy}
  restart: on-failure

x-sim-environment: &sim-environment
  LF_ZENOH_CONNECT: tls/zenoh-router:${LF_ZENOH_PORT:-7447}

# A worker is healthy once its liveliness token is up on the bus.
x-sim-health: &sim-health
  interval: 5s
  timeout: 10s
  retries: 60
  start_period: 10s

services:
  zenoh-router:
    build: {context: ., dockerfile: services/sim/Dockerfile}
    image: linguafluid-sim
    # --guard: HAProxy holds the port and hands the router only TLS clients (linguafluid.bus.guard: Zenoh's own
    # listener does not hold against a flood of sockets from anyone)
    command: ["python", "-m", "linguafluid.bus.router", "--listen", "tls/0.0.0.0:${LF_ZENOH_PORT:-7447}", "--guard"]
    environment:
      LF_ZENOH_USERS_FILE: /run/secrets/zenoh-users
      LF_ZENOH_CONFIG: /run/secrets/zenoh-router  # its TLS certificate, and the CA every session's must chain to
    secrets: [zenoh-users, zenoh-router, zenoh-health]
    healthcheck:  # a real session, with credentials: a bare TCP connect passes while the router refuses everyone
      test: ["CMD", "python", "-m", "linguafluid.sim.health", "--router", "--config", "/run/secrets/zenoh-health",
             "--connect", "tcp/localhost:${LF_ZENOH_PORT:-7447}", "--timeout", "2"]
      interval: 2s
      timeout: 3s
      retries: 30
    restart: unless-stopped

  embedder:
    build: {context: ., dockerfile: services/embedder/Dockerfile}
    image: linguafluid-embedder
    command: ["python", "-m", "linguafluid.embedder"]
    environment:
      LF_EMBEDDER_MODELS: ${LF_EMBEDDER_MODELS:-all-mpnet-base-v2}
      LF_EMBEDDER_HOST: 0.0.0.0
      LF_EMBEDDER_PORT: ${LF_EMBEDDER_PORT:-8100}
      LF_EMBEDDER_COMPILE: ${LF_EMBEDDER_COMPILE:-false}  # true: 1.3x per batch for minutes of start-up (docs/architecture.md)
      LF_EMBEDDER_CACHE_DIR: .cache/embeddings
      LF_EMBEDDER_API_KEY_FILE: /run/secrets/embedder-key
    secrets: [embedder-key]
    # a host port per replica (`--scale embedder=2`: 8100 and 8101); the trainer reaches every replica by the
    # service's name, and natively replica k listens on LF_EMBEDDER_PORT + k with the trainer given each URL
    ports: ["127.0.0.1:${LF_EMBEDDER_HOST_PORTS:-8100-8101}:${LF_EMBEDDER_PORT:-8100}"]
    volumes:
      - embedding-cache:/app/.cache
    healthcheck:
      test: ["CMD", "python", "-c",
             "import urllib.request; urllib.request.urlopen('http://localhost:${LF_EMBEDDER_PORT:-8100}/ready', timeout=2)"]
      interval: 5s
      timeout: 3s
      retries: 120
      start_period: 30s
    restart: unless-stopped

  sim-pendulum:
    <<: *sim
    command: ["python", "-m", "linguafluid.sim", "--task", "pendulum"]  # its envs: the task record's worker_envs
    environment: {<<: *sim-environment, LF_ZENOH_CONFIG: /run/secrets/zenoh-sim-pendulum}
    secrets: [zenoh-sim-pendulum, zenoh-health]
    healthcheck:
      <<: *sim-health
      test: ["CMD", "python", "-m", "linguafluid.sim.health", "--task", "pendulum", "--config", "/run/secrets/zenoh-health"]

  sim-burgers:
    <<: *sim
    command: ["python", "-m", "linguafluid.sim", "--task", "burgers"]  # its envs: the task record's worker_envs
    environment: {<<: *sim-environment, LF_ZENOH_CONFIG: /run/secrets/zenoh-sim-burgers}
    secrets: [zenoh-sim-burgers, zenoh-health]
    healthcheck:
      <<: *sim-health
      test: ["CMD", "python", "-m", "linguafluid.sim.health", "--task", "burgers", "--config", "/run/secrets/zenoh-health"]
    profiles: [burgers]

  sim-cylinder:
    <<: *sim
    command: ["python", "-m", "linguafluid.sim", "--task", "cylinder"]  # its envs: the task record's worker_envs
    environment:
      <<: *sim-environment
      LF_ZENOH_CONFIG: /run/secrets/zenoh-sim-cylinder
      LF_LBM_CACHE_DIR: .cache/lbm  # the warm-up flow, computed once per configuration
      NUMBA_NUM_THREADS: "2"  # one env per thread
    secrets: [zenoh-sim-cylinder, zenoh-health]
    volumes:
      - lbm-cache:/app/.cache
    healthcheck:
      <<: *sim-health
      test: ["CMD", "python", "-m", "linguafluid.sim.health", "--task", "cylinder", "--config", "/run/secrets/zenoh-health"]
    profiles: [cylinder]

  # Any registered Gymnasium id, LF_ENV_ID (its task is named after it): the worker of a config that is not ours;
  # LF_ENV_IMPORT: the module that registers it, where one must be imported (it must be installed in the image).
  # Its credentials are for CartPole-v1's task: another id needs `linguafluid credentials --worker sim-gym=<task>`
  # (the id, with '/' as '.'); `linguafluid up --config` writes them itself.
  sim-gym:
    <<: *sim
    command: ["python", "-m", "linguafluid.sim", "--env-id", "${LF_ENV_ID:-CartPole-v1}",
              "--import", "${LF_ENV_IMPORT:-linguafluid}", "--envs", "1"]
    environment: {<<: *sim-environment, LF_ZENOH_CONFIG: /run/secrets/zenoh-sim-gym}
    secrets: [zenoh-sim-gym, zenoh-health]
    healthcheck:
      <<: *sim-health
      test: ["CMD", "python", "-m", "linguafluid.sim.health", "--env-id", "${LF_ENV_ID:-CartPole-v1}",
             "--config", "/run/secrets/zenoh-health"]
    profiles: [gym]

  trainer:
    build: {context: ., dockerfile: services/trainer/Dockerfile}
    image: linguafluid-trainer
    command: ["python", "-m", "linguafluid.trainer", "run", "--config",
              "${LF_CONFIG_DIR:-configs}/${LF_TASK:-pendulum}.yaml",
              "--timesteps", "${LF_TIMESTEPS:-160000}", "--episodes", "${LF_EVAL_EPISODES:-20}",
              "--runs", "${LF_RUNS_DIR:-runs}", "--no-progress"]
    environment:
      LF_ZENOH_CONNECT: tls/zenoh-router:${LF_ZENOH_PORT:-7447}
      LF_ZENOH_CONFIG: /run/secrets/zenoh-trainer
      LF_EMBEDDER_URL: http://embedder:${LF_EMBEDDER_PORT:-8100}
      LF_EMBEDDER_API_KEY_FILE: /run/secrets/embedder-key
      LF_BASELINE_RUNS: ${LF_BASELINE_RUNS:-docs/results}  # the committed physical runs `run` prints beside its own
      # the workers above: a trainer of one of these tasks uses exactly them (a gym id's: found by discovery)
      LF_WORKERS: pendulum/sim-pendulum,burgers/sim-burgers,cylinder/sim-cylinder
    secrets: [zenoh-trainer, embedder-key]
    volumes:
      - ./runs:/app/runs
      - ./docs/results:/app/docs/results:ro
    depends_on:
      embedder: {condition: service_healthy}
      sim-pendulum: {condition: service_healthy}
    restart: "no"

  dashboard:
    build: {context: ., dockerfile: services/dashboard/Dockerfile}
    image: linguafluid-dashboard
    command: ["python", "-m", "linguafluid.dashboard", "--connect", "tls/zenoh-router:${LF_ZENOH_PORT:-7447}",
              "--host", "0.0.0.0", "--port", "${LF_DASHBOARD_PORT:-8200}"]
    environment:
      LF_ZENOH_CONFIG: /run/secrets/zenoh-observer
      LF_DASHBOARD_API_KEY_FILE: /run/secrets/dashboard-key  # a browser opens /?key=<dashboard.key> once
    secrets: [zenoh-observer, dashboard-key]
    ports: ["127.0.0.1:${LF_DASHBOARD_PORT:-8200}:${LF_DASHBOARD_PORT:-8200}"]
    healthcheck:
      test: ["CMD", "python", "-c",
             "import urllib.request; urllib.request.urlopen('http://localhost:${LF_DASHBOARD_PORT:-8200}/health', timeout=2)"]
      interval: 2s
      timeout: 3s
      retries: 30
    depends_on:
      zenoh-router: {condition: service_healthy}
    restart: unless-stopped

  tensorboard:
    build: {context: ., dockerfile: services/trainer/Dockerfile}
    image: linguafluid-trainer
    command: ["tensorboard", "--logdir", "runs", "--host", "0.0.0.0", "--port", "6006"]
    ports: ["127.0.0.1:6006:6006"]
    healthcheck:
      test: ["CMD", "python", "-c", "import urllib.request; urllib.request.urlopen('http://localhost:6006/', timeout=2)"]
      interval: 5s
      timeout: 3s
      retries: 30
    volumes:
      - ./runs:/app/runs
    profiles: [tools]

volumes:
  embedding-cache:
  lbm-cache:

# Written by `linguafluid credentials` (or `linguafluid up`): one Zenoh password and certificate per role and per
# worker service, the router's user list and certificate, the embedder's and the dashboard's keys.
secrets:
  zenoh-users: {file: "${LF_CREDENTIALS_DIR:?run linguafluid credentials}/users.txt"}
  zenoh-router: {file: "${LF_CREDENTIALS_DIR:?run linguafluid credentials}/router.json5"}
  zenoh-health: {file: "${LF_CREDENTIALS_DIR:?run linguafluid credentials}/health.json5"}
  zenoh-sim-pendulum: {file: "${LF_CREDENTIALS_DIR:?run linguafluid credentials}/worker-sim-pendulum.json5"}
  zenoh-sim-burgers: {file: "${LF_CREDENTIALS_DIR:?run linguafluid credentials}/worker-sim-burgers.json5"}
  zenoh-sim-cylinder: {file: "${LF_CREDENTIALS_DIR:?run linguafluid credentials}/worker-sim-cylinder.json5"}
  zenoh-sim-gym: {file: "${LF_CREDENTIALS_DIR:?run linguafluid credentials}/worker-sim-gym.json5"}
  zenoh-trainer: {file: "${LF_CREDENTIALS_DIR:?run linguafluid credentials}/trainer.json5"}
  zenoh-observer: {file: "${LF_CREDENTIALS_DIR:?run linguafluid credentials}/observer.json5"}
  embedder-key: {file: "${LF_CREDENTIALS_DIR:?run linguafluid credentials}/embedder.key"}
  dashboard-key: {file: "${LF_CREDENTIALS_DIR:?run linguafluid credentials}/dashboard.key"}
