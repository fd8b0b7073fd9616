"""Pure physics cores: no Gymnasium, Zenoh or HTTP imports."""
