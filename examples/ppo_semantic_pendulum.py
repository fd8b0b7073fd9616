"""PPO on Pendulum-v1 trained on a semantic reward served by the LinguaFluid embedder: a single file, CleanRL style
(after CleanRL's ppo_continuous_action.py), no Stable-Baselines3.

The only LinguaFluid line is `SemanticRewardVector(envs, spec, url)`: the env's reward is replaced by the spec's
(one HTTP request per vector step at most; the wrapper's sentence cache answers most steps), and the physical
reward, which the episode statistics record, stays in the infos. Needs torch and gymnasium, and a running embedder:

    linguafluid embedder --models all-mpnet-base-v2 &
    python examples/ppo_semantic_pendulum.py --spec configs/pendulum.yaml --total-timesteps 1000000 --seed 1

At the end it evaluates the deterministic policy on `--eval-episodes` unseen seeds (10,000 and up) and prints the
mean physical return.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np
import torch
from linguafluid.client import SemanticRewardVector
from torch import nn
from torch.distributions.normal import Normal


def parse_args() -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--spec", default="configs/pendulum.yaml", help="a config YAML, a spec JSON, or a spec id")
    parser.add_argument("--url", default=None, help="the embedder (default: $LF_EMBEDDER_URL or 127.0.0.1:8100)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--total-timesteps", type=int, default=1_000_000)
    parser.add_argument("--learning-rate", type=float, default=3e-4)
    parser.add_argument("--num-envs", type=int, default=4)
    parser.add_argument("--num-steps", type=int, default=512, help="steps per env per rollout")
    parser.add_argument("--gamma", type=float, default=0.99)
    parser.add_argument("--gae-lambda", type=float, default=0.95)
    parser.add_argument("--num-minibatches", type=int, default=32)
    parser.add_argument("--update-epochs", type=int, default=10)
    parser.add_argument("--clip-coef", type=float, default=0.2)
    parser.add_argument("--ent-coef", type=float, default=0.01)
    parser.add_argument("--vf-coef", type=float, default=0.5)
    parser.add_argument("--max-grad-norm", type=float, default=0.5)
    parser.add_argument("--eval-episodes", type=int, default=20)
    return parser.parse_args()


def make_env() -> gym.Env:
    env = gym.make("Pendulum-v1")
    env = gym.wrappers.ClipAction(env)
    return env


def layer(in_features: int, out_features: int, std: float = np.sqrt(2)) -> nn.Linear:
    linear = nn.Linear(in_features, out_features)
    nn.init.orthogonal_(linear.weight, std)
    nn.init.constant_(linear.bias, 0.0)
    return linear


class Agent(nn.Module):
    def __init__(self, observations: int, actions: int) -> None:
        super().__init__()
        self.critic = nn.Sequential(layer(observations, 64), nn.Tanh(), layer(64, 64), nn.Tanh(), layer(64, 1, std=1.0))
        self.actor_mean = nn.Sequential(
            layer(observations, 64), nn.Tanh(), layer(64, 64), nn.Tanh(), layer(64, actions, std=0.01)
        )
        self.actor_logstd = nn.Parameter(torch.zeros(1, actions))

    def get_value(self, x: torch.Tensor) -> torch.Tensor:
        return self.critic(x)

    def get_action_and_value(self, x: torch.Tensor, action: torch.Tensor | None = None):  # type: ignore[no-untyped-def]
        mean = self.actor_mean(x)
        probs = Normal(mean, self.actor_logstd.expand_as(mean).exp())
        if action is None:
            action = probs.sample()
        return action, probs.log_prob(action).sum(1), probs.entropy().sum(1), self.critic(x)


def evaluate(agent: Agent, episodes: int, low: np.ndarray, high: np.ndarray) -> list[float]:
    """Deterministic (mean-action) episodes on seeds 10,000 and up, scored by the env's own reward."""
    env = gym.make("Pendulum-v1")
    returns = []
    for episode in range(episodes):
        obs, _ = env.reset(seed=10_000 + episode)
        total, done = 0.0, False
        while not done:
            with torch.no_grad():
                mean = agent.actor_mean(torch.as_tensor(obs, dtype=torch.float32)[None])
            obs, reward, terminated, truncated, _ = env.step(np.clip(mean.numpy()[0], low, high))
            total += float(reward)
            done = terminated or truncated
        returns.append(total)
    env.close()
    return returns


def main() -> None:
    args = parse_args()
    batch_size = args.num_envs * args.num_steps
    minibatch_size = batch_size // args.num_minibatches
    iterations = max(args.total_timesteps // batch_size, 1)
    np.random.seed(args.seed)
    torch.manual_seed(args.seed)
    torch.set_num_threads(1)

    # Same-step autoreset: a finished env's final observation comes in infos["final_obs"] (the semantic wrapper scores
    # it there), so every stored step is a real transition; truncated episodes are bootstrapped from it below.
    envs = gym.vector.SyncVectorEnv(
        [make_env for _ in range(args.num_envs)], autoreset_mode=gym.vector.AutoresetMode.SAME_STEP
    )
    envs = gym.wrappers.vector.RecordEpisodeStatistics(envs)  # physical returns: it sits inside the semantic reward
    envs = SemanticRewardVector(envs, args.spec, url=args.url)
    obs_size = int(np.prod(envs.single_observation_space.shape))
    act_size = int(np.prod(envs.single_action_space.shape))
    low, high = envs.single_action_space.low, envs.single_action_space.high
    agent = Agent(obs_size, act_size)
    optimizer = torch.optim.Adam(agent.parameters(), lr=args.learning_rate, eps=1e-5)

    observations = torch.zeros((args.num_steps, args.num_envs, obs_size))
    actions = torch.zeros((args.num_steps, args.num_envs, act_size))
    logprobs = torch.zeros((args.num_steps, args.num_envs))
    rewards = torch.zeros((args.num_steps, args.num_envs))
    dones = torch.zeros((args.num_steps, args.num_envs))
    values = torch.zeros((args.num_steps, args.num_envs))

    started = time.time()
    obs, _ = envs.reset(seed=args.seed)
    next_obs, next_done = torch.as_tensor(obs, dtype=torch.float32), torch.zeros(args.num_envs)
    physical_returns: list[float] = []
    step = 0
    for iteration in range(1, iterations + 1):
        optimizer.param_groups[0]["lr"] = (1.0 - (iteration - 1.0) / iterations) * args.learning_rate
        for t in range(args.num_steps):
            step += args.num_envs
            observations[t], dones[t] = next_obs, next_done
            with torch.no_grad():
                action, logprob, _, value = agent.get_action_and_value(next_obs)
            values[t], actions[t], logprobs[t] = value.flatten(), action, logprob
            obs, reward, terminated, truncated, infos = envs.step(np.clip(action.numpy(), low, high))
            rewards[t] = torch.as_tensor(reward, dtype=torch.float32)
            if np.any(truncated):  # a time limit is no terminal state: add the discounted value of where it stopped
                final = torch.as_tensor(np.stack(infos["final_obs"][truncated]), dtype=torch.float32)
                with torch.no_grad():
                    rewards[t, truncated] += args.gamma * agent.get_value(final).flatten()
            next_obs = torch.as_tensor(obs, dtype=torch.float32)
            next_done = torch.as_tensor(np.logical_or(terminated, truncated), dtype=torch.float32)
            if "episode" in infos:
                physical_returns += [float(r) for r in infos["episode"]["r"][infos["_episode"]]]

        with torch.no_grad():  # generalized advantage estimation
            next_value = agent.get_value(next_obs).reshape(1, -1)
            advantages = torch.zeros_like(rewards)
            last = 0.0
            for t in reversed(range(args.num_steps)):
                not_done = 1.0 - (next_done if t == args.num_steps - 1 else dones[t + 1])
                following = next_value if t == args.num_steps - 1 else values[t + 1]
                delta = rewards[t] + args.gamma * following * not_done - values[t]
                advantages[t] = last = delta + args.gamma * args.gae_lambda * not_done * last
            returns = advantages + values

        b_obs, b_actions = observations.reshape(-1, obs_size), actions.reshape(-1, act_size)
        b_logprobs, b_advantages = logprobs.reshape(-1), advantages.reshape(-1)
        b_returns = returns.reshape(-1)
        order = np.arange(batch_size)
        for _ in range(args.update_epochs):
            np.random.shuffle(order)
            for start in range(0, batch_size, minibatch_size):
                mb = order[start : start + minibatch_size]
                _, newlogprob, entropy, newvalue = agent.get_action_and_value(b_obs[mb], b_actions[mb])
                ratio = (newlogprob - b_logprobs[mb]).exp()
                mb_adv = (b_advantages[mb] - b_advantages[mb].mean()) / (b_advantages[mb].std() + 1e-8)
                pg_loss = torch.max(-mb_adv * ratio, -mb_adv * ratio.clamp(1 - args.clip_coef, 1 + args.clip_coef))
                v_loss = 0.5 * ((newvalue.view(-1) - b_returns[mb]) ** 2).mean()
                loss = pg_loss.mean() - args.ent_coef * entropy.mean() + args.vf_coef * v_loss
                optimizer.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(agent.parameters(), args.max_grad_norm)
                optimizer.step()
        recent = physical_returns[-20:]
        print(
            f"step {step:,}: physical return {np.mean(recent) if recent else float('nan'):.1f} (last 20 episodes), "
            f"semantic reward {rewards.mean():.3f}/step, {step / (time.time() - started):.0f} steps/s, "
            f"{envs.scorer.requests} reward requests",
            flush=True,
        )
    envs.close()
    scores = evaluate(agent, args.eval_episodes, low, high)
    print(f"evaluation: physical return {np.mean(scores):.1f} +- {np.std(scores):.1f} over {len(scores)} unseen seeds")


if __name__ == "__main__":
    main()
