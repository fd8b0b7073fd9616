#!/usr/bin/env bash
# The reward service from curl alone: register the default pendulum reward spec, score five raw observations
# (cos theta, sin theta, theta_dot) of Gymnasium's Pendulum-v1, and two with the torque that reached them (a spec
# that reads the action), score a weighted sum of two specs, then have specs proposed for CartPole-v1.
#   bash examples/curl/walkthrough.sh [URL]        (default http://127.0.0.1:8100; LF_EMBEDDER_API_KEY if set)
set -euo pipefail
URL="${1:-http://127.0.0.1:8100}"
HERE="$(cd "$(dirname "$0")" && pwd)"
AUTH=()
if [ -n "${LF_EMBEDDER_API_KEY:-}" ]; then AUTH=(-H "Authorization: Bearer ${LF_EMBEDDER_API_KEY}"); fi

# 1. Register the spec (201 the first time, 200 with the same id after): the id is a hash of the spec.
registered=$(curl -sS --fail-with-body "${AUTH[@]}" -H 'content-type: application/json' \
  -d @"$HERE/pendulum-spec.json" "$URL/v1/specs")
echo "$registered"
id=$(printf '%s' "$registered" | sed -E 's/.*"id":"(rs-[0-9a-f]+)".*/\1/')

# 2. Score raw observations: upright and still, nearly upright, horizontal and swinging, hanging, spinning.
curl -sS --fail-with-body "${AUTH[@]}" -H 'content-type: application/json' "$URL/v1/specs/$id/rewards" -d '{
  "observations": [[1.0, 0.0, 0.0], [0.99, 0.14, 0.5], [0.0, 1.0, 3.0], [-1.0, 0.0, 0.0], [-0.5, 0.87, 7.5]]}'
echo

# 2b. A spec whose quantity reads the action that reached the state (the torque): the actions go beside the
#     observations, one per state (without them the answer is a 422 naming the quantity).
torque=$(curl -sS --fail-with-body "${AUTH[@]}" -H 'content-type: application/json' \
  -d @"$HERE/pendulum-torque-spec.json" "$URL/v1/specs")
torque_id=$(printf '%s' "$torque" | sed -E 's/.*"id":"(rs-[0-9a-f]+)".*/\1/')
curl -sS --fail-with-body "${AUTH[@]}" -H 'content-type: application/json' "$URL/v1/specs/$torque_id/rewards" -d '{
  "observations": [[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]], "actions": [[0.0], [1.5]]}'
echo

# 2c. A weighted spec: the reward above (weight 0.8) plus the speed in plain numbers (0.2), each part with its own
#     goal and transform. Its rewards are the parts' own, weighted and summed; its sentences, the parts' joined by |.
weighted=$(curl -sS --fail-with-body "${AUTH[@]}" -H 'content-type: application/json' \
  -d @"$HERE/pendulum-weighted-spec.json" "$URL/v1/specs")
weighted_id=$(printf '%s' "$weighted" | sed -E 's/.*"id":"(rs-[0-9a-f]+)".*/\1/')
curl -sS --fail-with-body "${AUTH[@]}" -H 'content-type: application/json' "$URL/v1/specs/$weighted_id/rewards" -d '{
  "observations": [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]}'
echo

# 3. Propose specs for a task of your own (CartPole-v1 here): a goal, a quantity with its target, sample states
#    with your own reward for each. The answer ranks the judged candidates; the first one's spec registers as in 1.
proposals=$(curl -sS --fail-with-body "${AUTH[@]}" -H 'content-type: application/json' \
  -d @"$HERE/cartpole-proposal.json" "$URL/v1/proposals")
echo "${proposals:0:600} ..."   # the answer's start: the top-ranked proposal
