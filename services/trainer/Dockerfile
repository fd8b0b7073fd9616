# The trainer (SB3 PPO) and TensorBoard. Build from the repository root:
#   docker build -f services/trainer/Dockerfile -t linguafluid-trainer .
FROM python:3.11-slim
ARG TORCH_INDEX=https://download.pytorch.org/whl/cpu
ENV PYTHONUNBUFFERED=1 PIP_NO_CACHE_DIR=1 PIP_DISABLE_PIP_VERSION_CHECK=1 NUMBA_CACHE_DIR=/tmp/numba \
    MPLCONFIGDIR=/tmp/matplotlib
WORKDIR /app
RUN pip install torch==2.13.0 --index-url ${TORCH_INDEX}
COPY locks/trainer.txt /tmp/lock.txt
RUN pip install --require-hashes -r /tmp/lock.txt && rm /tmp/lock.txt  # every dependency at its locked hash
COPY pyproject.toml README.md ./
COPY proto proto
COPY services services
COPY configs configs
RUN pip install --no-deps '.[trainer]'
RUN useradd --create-home --uid 10001 linguafluid && mkdir -p /app/runs && chown -R linguafluid /app
USER linguafluid
CMD ["python", "-m", "linguafluid.trainer", "run", "--config", "configs/pendulum.yaml"]
