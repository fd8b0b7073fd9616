# Sim workers and the Zenoh router. Build from the repository root:
#   docker build -f services/sim/Dockerfile -t linguafluid-sim .
FROM python:3.11-slim
ENV PYTHONUNBUFFERED=1 PIP_NO_CACHE_DIR=1 PIP_DISABLE_PIP_VERSION_CHECK=1 NUMBA_CACHE_DIR=/tmp/numba
# HAProxy: the router's guard (`linguafluid router --guard`)
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends haproxy && rm -rf /var/lib/apt/lists/*
WORKDIR /app
COPY locks/sim.txt /tmp/lock.txt
RUN pip install --require-hashes -r /tmp/lock.txt && rm /tmp/lock.txt  # every dependency at its locked hash
COPY pyproject.toml README.md ./
COPY proto proto
COPY services services
RUN pip install --no-deps '.[sim]'
RUN useradd --create-home --uid 10001 linguafluid && chown -R linguafluid /app
USER linguafluid
EXPOSE 7447
CMD ["python", "-m", "linguafluid.sim", "--task", "pendulum", "--envs", "1"]
