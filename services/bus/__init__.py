"""The bus: Zenoh sessions as LinguaFluid opens them (`session`), the stack's credentials and access roles
(`credentials`), and the router (`router`). The sim workers, the trainer and the dashboard all reach each other
through it; it needs Zenoh and nothing of the simulation. The key expressions are contracts, in
`linguafluid.proto.keys`."""
