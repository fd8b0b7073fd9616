# GPU override: `docker compose -f docker-compose.yml -f docker-compose.gpu.yml up`.
# The embedder picks CUDA and bf16 by itself (LF_EMBEDDER_DEVICE=auto, LF_EMBEDDER_PRECISION=auto).
services:
  embedder:
    build:
      args:
        TORCH_INDEX: https://download.pytorch.org/whl/cu128
    environment:  # a GPU encodes far more than the CPU default of 1,000 new texts a second per client allows
      LF_EMBEDDER_CLIENT_TEXTS_PER_S: ${LF_EMBEDDER_CLIENT_TEXTS_PER_S:-20000}
    deploy:
      resources:
        reservations:
          devices: [{driver: nvidia, count: 1, capabilities: [gpu]}]
  trainer:
    deploy:
      resources:
        reservations:
          devices: [{driver: nvidia, count: 1, capabilities: [gpu]}]
