# The embedder: FastAPI + sentence-transformers. Build from the repository root:
#   docker build -f services/embedder/Dockerfile -t linguafluid-embedder .
FROM python:3.11-slim
ARG TORCH_INDEX=https://download.pytorch.org/whl/cpu
ENV PYTHONUNBUFFERED=1 PIP_NO_CACHE_DIR=1 PIP_DISABLE_PIP_VERSION_CHECK=1 LF_MODEL_DIR=/models
WORKDIR /app
# Heavy, rarely changing layers first: torch, then the models (models.py needs only the standard library).
RUN pip install torch==2.13.0 --index-url ${TORCH_INDEX}
COPY services/embedder/models.py /tmp/models.py
RUN python /tmp/models.py fetch all-mpnet-base-v2 all-MiniLM-L6-v2 && rm /tmp/models.py
COPY locks/embedder.txt /tmp/lock.txt
RUN pip install --require-hashes -r /tmp/lock.txt && rm /tmp/lock.txt  # every dependency at its locked hash
COPY pyproject.toml README.md ./
COPY proto proto
COPY services services
RUN pip install --no-deps '.[embedder]'
RUN useradd --create-home --uid 10001 linguafluid && mkdir -p /app/.cache && chown -R linguafluid /app
USER linguafluid
EXPOSE 8100
CMD ["python", "-m", "linguafluid.embedder"]
