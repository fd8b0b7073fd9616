# Burgers-v0 reward candidates for `prompts --candidates` (bench/prompt_search.py). The paper's binned L2 template,
# and variants: numbers alone, words alone, and the paper's contrasted with the rest state (zero control, L2 ~ 0.54).
- &paper
  name: paper
  goal: "Level A L2 = 0.00"
  template: &paper_template
    format: "{level} L2 = {l2:.2f}"
    quantities: &l2
      l2: 'info["observation_l2"]'
    labels: &levels
      level:
        of: l2
        edges: [0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1]
        names: ["Level A", "Level B", "Level C", "Level D", "Level E", "excellent", "better", "good", "normal",
                "bad", "collapse"]
- <<: *paper
  name: paper-contrast
  reward_transform: {kind: contrast, baseline: "excellent L2 = 0.54"}
- name: numbers
  goal: "L2 = 0.00"
  template:
    format: "L2 = {l2:.2f}"
    quantities: *l2
- name: words
  goal: "The flow is perfectly calm"
  template:
    format: "The flow is {calm}"
    quantities: *l2
    labels:
      calm:
        of: l2
        edges: [0.1, 0.2, 0.4, 0.6, 0.8, 1.0]
        names: ["perfectly calm", "nearly calm", "slightly disturbed", "disturbed", "wavy", "rough", "violent"]
- <<: *paper
  name: paper-minilm
  model: all-MiniLM-L6-v2
