# Pendulum-v1 reward candidates for `prompts --candidates` (studies/prompt_search.py runs them all; the table and its
# reading are in docs/results/prompt-search.md). Anchors: a template, a goal, a transform, a model.
- &paper
  name: paper
  goal: "The state is at angle = 0.00, theta_dot = 0.00"
  template: &paper_template
    format: "The state is at angle = {theta:.2f}, theta_dot = {theta_dot:.2f}"
    quantities: &angle_and_rate
      theta: "atan2(obs[1], obs[0])"
      theta_dot: "obs[2]"
- <<: *paper
  name: paper-projection
  reward_transform: {kind: projection, alpha: 1.0, baseline: "The state is at angle = 3.14, theta_dot = 0.00"}
- <<: *paper
  name: paper-contrast
  reward_transform: {kind: contrast, baseline: "The state is at angle = 3.14, theta_dot = 0.00"}
- &paper1
  name: paper-1dp
  goal: "The state is at angle = 0.0, theta_dot = 0.0"
  template:
    format: "The state is at angle = {theta:.1f}, theta_dot = {theta_dot:.1f}"
    quantities: *angle_and_rate
- <<: *paper1
  name: paper-1dp-projection
  reward_transform: {kind: projection, alpha: 1.0, baseline: "The state is at angle = 3.1, theta_dot = 0.0"}
- <<: *paper1
  name: paper-1dp-contrast
  reward_transform: {kind: contrast, baseline: "The state is at angle = 3.1, theta_dot = 0.0"}
- &degrees
  name: degrees
  goal: "The pendulum is 0 degrees from upright, turning at 0.0 rad/s"
  template:
    format: "The pendulum is {deviation:.0f} degrees from upright, turning at {theta_dot:.1f} rad/s"
    quantities: &deviation_and_rate
      deviation: "abs(atan2(obs[1], obs[0])) * 57.29578"
      theta_dot: "obs[2]"
- <<: *degrees
  name: degrees-contrast
  reward_transform: {kind: contrast, baseline: "The pendulum is 180 degrees from upright, turning at 0.0 rad/s"}
- <<: *degrees
  name: degrees-projection
  reward_transform: {kind: projection, alpha: 1.0, baseline: "The pendulum is 180 degrees from upright, turning at 0.0 rad/s"}
- &words_numbers
  name: words-numbers
  goal: "The pendulum is upright, 0 degrees from upright, and still"
  template: &words_numbers_template
    format: "The pendulum is {position}, {deviation:.0f} degrees from upright, and {motion}"
    quantities: &deviation_rate_speed
      deviation: "abs(atan2(obs[1], obs[0])) * 57.29578"
      speed: "abs(obs[2])"
    labels: &position_motion
      position:
        of: deviation
        edges: [5, 15, 30, 60, 90, 120, 150, 170]
        names: ["upright", "nearly upright", "slightly tilted", "tilted", "leaning far over", "below horizontal",
                "hanging low", "nearly hanging down", "hanging straight down"]
      motion:
        of: speed
        edges: [0.25, 1.0, 2.5, 5.0]
        names: ["still", "moving slowly", "swinging", "swinging fast", "spinning wildly"]
- <<: *words_numbers
  name: words-numbers-contrast
  reward_transform: {kind: contrast, baseline: "The pendulum is hanging straight down, 180 degrees from upright, and still"}
- &words
  name: words
  goal: "The pendulum is upright and still"
  template: &words_template
    format: "The pendulum is {position} and {motion}"
    quantities: *deviation_rate_speed
    labels: *position_motion
- <<: *words
  name: words-contrast
  reward_transform: {kind: contrast, baseline: "The pendulum is hanging straight down and still"}
- <<: *words
  name: words-projection
  reward_transform: {kind: projection, alpha: 0.75, baseline: "The pendulum is hanging straight down and still"}
- <<: *words
  name: words-goal-balanced
  goal: "The pendulum is balanced upright, perfectly still"
- <<: *words
  name: words-goal-inverted
  goal: "The inverted pendulum stands straight up without moving"
- &height
  name: height
  goal: "The tip of the pendulum is at height 1.00 and moves at 0.0 rad/s"
  template:
    format: "The tip of the pendulum is at height {height:.2f} and moves at {theta_dot:.1f} rad/s"
    quantities:
      height: "obs[0]"
      theta_dot: "obs[2]"
- <<: *height
  name: height-contrast
  reward_transform: {kind: contrast, baseline: "The tip of the pendulum is at height -1.00 and moves at 0.0 rad/s"}
# The same front-runners on all-MiniLM-L6-v2.
- <<: *paper
  name: paper-minilm
  model: all-MiniLM-L6-v2
- <<: *paper1
  name: paper-1dp-projection-minilm
  model: all-MiniLM-L6-v2
  reward_transform: {kind: projection, alpha: 1.0, baseline: "The state is at angle = 3.1, theta_dot = 0.0"}
- <<: *words_numbers
  name: words-numbers-contrast-minilm
  model: all-MiniLM-L6-v2
  reward_transform: {kind: contrast, baseline: "The pendulum is hanging straight down, 180 degrees from upright, and still"}
- <<: *degrees
  name: degrees-contrast-minilm
  model: all-MiniLM-L6-v2
  reward_transform: {kind: contrast, baseline: "The pendulum is 180 degrees from upright, turning at 0.0 rad/s"}
