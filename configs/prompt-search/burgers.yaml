# Burgers-v0 reward candidates for `prompts --candidates` (studies/prompt_search.py). The paper's binned L2 template,
# and variants: numbers alone, words alone, the paper's contrasted with the rest state (zero control, L2 ~ 0.54),
# a ladder of nine stillness words ordered as all-mpnet-base-v2 ranks them, on a log scale of L2, and two ladders of
# ten words whose cosines fall about in proportion to L2 (the second, the default, with its rungs lower).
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
- name: ladder
  goal: "The fluid is perfectly still"
  template:
    format: "The fluid is {stillness}"
    quantities: *l2
    labels:
      stillness:
        of: l2
        edges: [0.015, 0.025, 0.04, 0.07, 0.12, 0.2, 0.35, 0.6]
        names: ["perfectly still", "very calm", "calm", "almost still", "rippled", "choppy", "rough", "very rough",
                "stormy"]
- name: ladder-even
  goal: "The fluid is perfectly still"
  template:
    format: "The fluid is {stillness}"
    quantities: *l2
    labels:
      stillness:
        of: l2
        edges: [0.015, 0.025, 0.04, 0.07, 0.12, 0.2, 0.3, 0.45, 0.7]
        names: &even_words ["perfectly still", "completely still", "totally still", "almost perfectly still",
                            "perfectly calm", "quite still", "calm", "mostly still", "moving", "stormy"]
- name: ladder-even-low
  goal: "The fluid is perfectly still"
  template:
    format: "The fluid is {stillness}"
    quantities: *l2
    labels:
      stillness:
        of: l2
        edges: [0.01, 0.015, 0.025, 0.04, 0.07, 0.12, 0.2, 0.3, 0.45]
        names: *even_words
