# The LinguaFluid stack. `docker compose up` runs it in containers; `linguafluid up` (make run) runs the same
# services natively as processes, reading this file: service names resolve to loopback, ports as written here.
#
#   docker compose up                          # router, embedder, workers, a pendulum training run, and the
#                                              # live dashboard on http://localhost:8200
#   docker compose up --scale sim-pendulum=4   # four pendulum workers: the trainer finds them by discovery
#   docker compose --profile tools up          # plus TensorBoard on http://localhost:6006
#   LF_TASK=cylinder docker compose --profile cylinder up   # the LBM cylinder task (likewise burgers)
#   docker compose -f docker-compose.yml -f docker-compose.gpu.yml up   # embedder and trainer on a GPU


x-sim: &sim
  build: {context: ., dockerfile: services/sim/Dockerfile}
  image: linguafluid-sim
  environment:
    LF_ZENOH_CONNECT: tcp/zenoh-router:${LF_ZENOH_PORT:-7447}
  depends_on:
    zenoh-router: {condition: service_started}
  restart: on-failure

services:
  zenoh-router:
    build: {context: ., dockerfile: services/sim/Dockerfile}
    image: linguafluid-sim
    command: ["python", "-m", "linguafluid.sim.router", "--listen", "tcp/0.0.0.0:${LF_ZENOH_PORT:-7447}"]
    ports: ["${LF_ZENOH_PORT:-7447}:${LF_ZENOH_PORT:-7447}"]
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
    ports: ["${LF_EMBEDDER_PORT:-8100}:${LF_EMBEDDER_PORT:-8100}"]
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
    command: ["python", "-m", "linguafluid.sim", "--task", "pendulum", "--envs", "1"]

  sim-burgers:
    <<: *sim
    command: ["python", "-m", "linguafluid.sim", "--task", "burgers", "--envs", "4"]
    profiles: [burgers]

  sim-cylinder:
    <<: *sim
    command: ["python", "-m", "linguafluid.sim", "--task", "cylinder", "--envs", "2"]
    environment:
      LF_ZENOH_CONNECT: tcp/zenoh-router:${LF_ZENOH_PORT:-7447}
      LF_LBM_CACHE_DIR: .cache/lbm  # the warm-up flow, computed once per configuration
      NUMBA_NUM_THREADS: "2"  # one env per thread
    volumes:
      - lbm-cache:/app/.cache
    profiles: [cylinder]

  trainer:
    build: {context: ., dockerfile: services/trainer/Dockerfile}
    image: linguafluid-trainer
    command: ["python", "-m", "linguafluid.trainer", "run", "--config", "configs/${LF_TASK:-pendulum}.yaml",
              "--timesteps", "${LF_TIMESTEPS:-160000}", "--episodes", "${LF_EVAL_EPISODES:-20}",
              "--runs", "${LF_RUNS_DIR:-runs}", "--no-progress"]
    environment:
      LF_ZENOH_CONNECT: tcp/zenoh-router:${LF_ZENOH_PORT:-7447}
      LF_EMBEDDER_URL: http://embedder:${LF_EMBEDDER_PORT:-8100}
    volumes:
      - ./runs:/app/runs
    depends_on:
      embedder: {condition: service_healthy}
      sim-pendulum: {condition: service_started}
    restart: "no"

  dashboard:
    build: {context: ., dockerfile: services/dashboard/Dockerfile}
    image: linguafluid-dashboard
    command: ["python", "-m", "linguafluid.dashboard", "--connect", "tcp/zenoh-router:${LF_ZENOH_PORT:-7447}",
              "--host", "0.0.0.0", "--port", "${LF_DASHBOARD_PORT:-8200}"]
    ports: ["${LF_DASHBOARD_PORT:-8200}:${LF_DASHBOARD_PORT:-8200}"]
    depends_on:
      zenoh-router: {condition: service_started}
    restart: unless-stopped

  tensorboard:
    build: {context: ., dockerfile: services/trainer/Dockerfile}
    image: linguafluid-trainer
    command: ["tensorboard", "--logdir", "runs", "--host", "0.0.0.0", "--port", "6006"]
    ports: ["6006:6006"]
    volumes:
      - ./runs:/app/runs
    profiles: [tools]

volumes:
  embedding-cache:
  lbm-cache:
