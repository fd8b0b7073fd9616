# The live dashboard. Build from the repository root:
#   docker build -f services/dashboard/Dockerfile -t linguafluid-dashboard .
FROM python:3.11-slim
ENV PYTHONUNBUFFERED=1 PIP_NO_CACHE_DIR=1 PIP_DISABLE_PIP_VERSION_CHECK=1
WORKDIR /app
COPY locks/dashboard.txt /tmp/lock.txt
RUN pip install --require-hashes -r /tmp/lock.txt && rm /tmp/lock.txt  # every dependency at its locked hash
COPY pyproject.toml README.md ./
COPY proto proto
COPY services services
RUN pip install --no-deps '.[dashboard]'
RUN useradd --create-home --uid 10001 linguafluid && chown -R linguafluid /app
USER linguafluid
EXPOSE 8200
CMD ["python", "-m", "linguafluid.dashboard", "--host", "0.0.0.0", "--port", "8200"]
