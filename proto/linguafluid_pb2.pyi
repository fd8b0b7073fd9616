from google.protobuf.internal import containers as _containers
from google.protobuf import descriptor as _descriptor
from google.protobuf import message as _message
from collections.abc import Iterable as _Iterable, Mapping as _Mapping
from typing import ClassVar as _ClassVar, Optional as _Optional, Union as _Union

DESCRIPTOR: _descriptor.FileDescriptor

class Tensor(_message.Message):
    __slots__ = ("data", "shape", "dtype")
    DATA_FIELD_NUMBER: _ClassVar[int]
    SHAPE_FIELD_NUMBER: _ClassVar[int]
    DTYPE_FIELD_NUMBER: _ClassVar[int]
    data: bytes
    shape: _containers.RepeatedScalarFieldContainer[int]
    dtype: str
    def __init__(self, data: _Optional[bytes] = ..., shape: _Optional[_Iterable[int]] = ..., dtype: _Optional[str] = ...) -> None: ...

class Box(_message.Message):
    __slots__ = ("low", "high")
    LOW_FIELD_NUMBER: _ClassVar[int]
    HIGH_FIELD_NUMBER: _ClassVar[int]
    low: Tensor
    high: Tensor
    def __init__(self, low: _Optional[_Union[Tensor, _Mapping]] = ..., high: _Optional[_Union[Tensor, _Mapping]] = ...) -> None: ...

class Discrete(_message.Message):
    __slots__ = ("n", "start")
    N_FIELD_NUMBER: _ClassVar[int]
    START_FIELD_NUMBER: _ClassVar[int]
    n: int
    start: int
    def __init__(self, n: _Optional[int] = ..., start: _Optional[int] = ...) -> None: ...

class MultiDiscrete(_message.Message):
    __slots__ = ("nvec", "start")
    NVEC_FIELD_NUMBER: _ClassVar[int]
    START_FIELD_NUMBER: _ClassVar[int]
    nvec: Tensor
    start: Tensor
    def __init__(self, nvec: _Optional[_Union[Tensor, _Mapping]] = ..., start: _Optional[_Union[Tensor, _Mapping]] = ...) -> None: ...

class EnvSpec(_message.Message):
    __slots__ = ("task", "env_id", "worker", "num_envs", "observation_space", "action_space", "max_episode_steps", "physical_metric", "make_kwargs_json", "discrete_action_space", "multi_discrete_action_space")
    TASK_FIELD_NUMBER: _ClassVar[int]
    ENV_ID_FIELD_NUMBER: _ClassVar[int]
    WORKER_FIELD_NUMBER: _ClassVar[int]
    NUM_ENVS_FIELD_NUMBER: _ClassVar[int]
    OBSERVATION_SPACE_FIELD_NUMBER: _ClassVar[int]
    ACTION_SPACE_FIELD_NUMBER: _ClassVar[int]
    MAX_EPISODE_STEPS_FIELD_NUMBER: _ClassVar[int]
    PHYSICAL_METRIC_FIELD_NUMBER: _ClassVar[int]
    MAKE_KWARGS_JSON_FIELD_NUMBER: _ClassVar[int]
    DISCRETE_ACTION_SPACE_FIELD_NUMBER: _ClassVar[int]
    MULTI_DISCRETE_ACTION_SPACE_FIELD_NUMBER: _ClassVar[int]
    task: str
    env_id: str
    worker: str
    num_envs: int
    observation_space: Box
    action_space: Box
    max_episode_steps: int
    physical_metric: str
    make_kwargs_json: str
    discrete_action_space: Discrete
    multi_discrete_action_space: MultiDiscrete
    def __init__(self, task: _Optional[str] = ..., env_id: _Optional[str] = ..., worker: _Optional[str] = ..., num_envs: _Optional[int] = ..., observation_space: _Optional[_Union[Box, _Mapping]] = ..., action_space: _Optional[_Union[Box, _Mapping]] = ..., max_episode_steps: _Optional[int] = ..., physical_metric: _Optional[str] = ..., make_kwargs_json: _Optional[str] = ..., discrete_action_space: _Optional[_Union[Discrete, _Mapping]] = ..., multi_discrete_action_space: _Optional[_Union[MultiDiscrete, _Mapping]] = ...) -> None: ...

class Info(_message.Message):
    __slots__ = ("scalars", "tensors")
    class ScalarsEntry(_message.Message):
        __slots__ = ("key", "value")
        KEY_FIELD_NUMBER: _ClassVar[int]
        VALUE_FIELD_NUMBER: _ClassVar[int]
        key: str
        value: float
        def __init__(self, key: _Optional[str] = ..., value: _Optional[float] = ...) -> None: ...
    class TensorsEntry(_message.Message):
        __slots__ = ("key", "value")
        KEY_FIELD_NUMBER: _ClassVar[int]
        VALUE_FIELD_NUMBER: _ClassVar[int]
        key: str
        value: Tensor
        def __init__(self, key: _Optional[str] = ..., value: _Optional[_Union[Tensor, _Mapping]] = ...) -> None: ...
    SCALARS_FIELD_NUMBER: _ClassVar[int]
    TENSORS_FIELD_NUMBER: _ClassVar[int]
    scalars: _containers.ScalarMap[str, float]
    tensors: _containers.MessageMap[str, Tensor]
    def __init__(self, scalars: _Optional[_Mapping[str, float]] = ..., tensors: _Optional[_Mapping[str, Tensor]] = ...) -> None: ...

class SpecRequest(_message.Message):
    __slots__ = ()
    def __init__(self) -> None: ...

class ResetRequest(_message.Message):
    __slots__ = ("seq", "seeds", "lease", "holder")
    SEQ_FIELD_NUMBER: _ClassVar[int]
    SEEDS_FIELD_NUMBER: _ClassVar[int]
    LEASE_FIELD_NUMBER: _ClassVar[int]
    HOLDER_FIELD_NUMBER: _ClassVar[int]
    seq: int
    seeds: _containers.RepeatedScalarFieldContainer[int]
    lease: bytes
    holder: str
    def __init__(self, seq: _Optional[int] = ..., seeds: _Optional[_Iterable[int]] = ..., lease: _Optional[bytes] = ..., holder: _Optional[str] = ...) -> None: ...

class ResetReply(_message.Message):
    __slots__ = ("seq", "observations", "infos")
    SEQ_FIELD_NUMBER: _ClassVar[int]
    OBSERVATIONS_FIELD_NUMBER: _ClassVar[int]
    INFOS_FIELD_NUMBER: _ClassVar[int]
    seq: int
    observations: Tensor
    infos: _containers.RepeatedCompositeFieldContainer[Info]
    def __init__(self, seq: _Optional[int] = ..., observations: _Optional[_Union[Tensor, _Mapping]] = ..., infos: _Optional[_Iterable[_Union[Info, _Mapping]]] = ...) -> None: ...

class StepRequest(_message.Message):
    __slots__ = ("seq", "actions", "compact_reply", "lease")
    SEQ_FIELD_NUMBER: _ClassVar[int]
    ACTIONS_FIELD_NUMBER: _ClassVar[int]
    COMPACT_REPLY_FIELD_NUMBER: _ClassVar[int]
    LEASE_FIELD_NUMBER: _ClassVar[int]
    seq: int
    actions: Tensor
    compact_reply: bool
    lease: bytes
    def __init__(self, seq: _Optional[int] = ..., actions: _Optional[_Union[Tensor, _Mapping]] = ..., compact_reply: _Optional[bool] = ..., lease: _Optional[bytes] = ...) -> None: ...

class StepReply(_message.Message):
    __slots__ = ("seq", "observations", "rewards", "terminated", "truncated", "terminal_observations", "infos", "info_envs", "compact")
    SEQ_FIELD_NUMBER: _ClassVar[int]
    OBSERVATIONS_FIELD_NUMBER: _ClassVar[int]
    REWARDS_FIELD_NUMBER: _ClassVar[int]
    TERMINATED_FIELD_NUMBER: _ClassVar[int]
    TRUNCATED_FIELD_NUMBER: _ClassVar[int]
    TERMINAL_OBSERVATIONS_FIELD_NUMBER: _ClassVar[int]
    INFOS_FIELD_NUMBER: _ClassVar[int]
    INFO_ENVS_FIELD_NUMBER: _ClassVar[int]
    COMPACT_FIELD_NUMBER: _ClassVar[int]
    seq: int
    observations: Tensor
    rewards: Tensor
    terminated: _containers.RepeatedScalarFieldContainer[bool]
    truncated: _containers.RepeatedScalarFieldContainer[bool]
    terminal_observations: Tensor
    infos: _containers.RepeatedCompositeFieldContainer[Info]
    info_envs: _containers.RepeatedScalarFieldContainer[int]
    compact: bool
    def __init__(self, seq: _Optional[int] = ..., observations: _Optional[_Union[Tensor, _Mapping]] = ..., rewards: _Optional[_Union[Tensor, _Mapping]] = ..., terminated: _Optional[_Iterable[bool]] = ..., truncated: _Optional[_Iterable[bool]] = ..., terminal_observations: _Optional[_Union[Tensor, _Mapping]] = ..., infos: _Optional[_Iterable[_Union[Info, _Mapping]]] = ..., info_envs: _Optional[_Iterable[int]] = ..., compact: _Optional[bool] = ...) -> None: ...

class ErrorReply(_message.Message):
    __slots__ = ("code", "message")
    CODE_FIELD_NUMBER: _ClassVar[int]
    MESSAGE_FIELD_NUMBER: _ClassVar[int]
    code: str
    message: str
    def __init__(self, code: _Optional[str] = ..., message: _Optional[str] = ...) -> None: ...

class StateUpdate(_message.Message):
    __slots__ = ("task", "worker", "seq", "total_steps", "episodes", "rewards", "physical_metric", "finished_returns", "unix_time", "refused_leased")
    TASK_FIELD_NUMBER: _ClassVar[int]
    WORKER_FIELD_NUMBER: _ClassVar[int]
    SEQ_FIELD_NUMBER: _ClassVar[int]
    TOTAL_STEPS_FIELD_NUMBER: _ClassVar[int]
    EPISODES_FIELD_NUMBER: _ClassVar[int]
    REWARDS_FIELD_NUMBER: _ClassVar[int]
    PHYSICAL_METRIC_FIELD_NUMBER: _ClassVar[int]
    FINISHED_RETURNS_FIELD_NUMBER: _ClassVar[int]
    UNIX_TIME_FIELD_NUMBER: _ClassVar[int]
    REFUSED_LEASED_FIELD_NUMBER: _ClassVar[int]
    task: str
    worker: str
    seq: int
    total_steps: int
    episodes: int
    rewards: Tensor
    physical_metric: Tensor
    finished_returns: _containers.RepeatedScalarFieldContainer[float]
    unix_time: float
    refused_leased: int
    def __init__(self, task: _Optional[str] = ..., worker: _Optional[str] = ..., seq: _Optional[int] = ..., total_steps: _Optional[int] = ..., episodes: _Optional[int] = ..., rewards: _Optional[_Union[Tensor, _Mapping]] = ..., physical_metric: _Optional[_Union[Tensor, _Mapping]] = ..., finished_returns: _Optional[_Iterable[float]] = ..., unix_time: _Optional[float] = ..., refused_leased: _Optional[int] = ...) -> None: ...

class Frame(_message.Message):
    __slots__ = ("task", "worker", "total_steps", "media_type", "image", "width", "height", "unix_time")
    TASK_FIELD_NUMBER: _ClassVar[int]
    WORKER_FIELD_NUMBER: _ClassVar[int]
    TOTAL_STEPS_FIELD_NUMBER: _ClassVar[int]
    MEDIA_TYPE_FIELD_NUMBER: _ClassVar[int]
    IMAGE_FIELD_NUMBER: _ClassVar[int]
    WIDTH_FIELD_NUMBER: _ClassVar[int]
    HEIGHT_FIELD_NUMBER: _ClassVar[int]
    UNIX_TIME_FIELD_NUMBER: _ClassVar[int]
    task: str
    worker: str
    total_steps: int
    media_type: str
    image: bytes
    width: int
    height: int
    unix_time: float
    def __init__(self, task: _Optional[str] = ..., worker: _Optional[str] = ..., total_steps: _Optional[int] = ..., media_type: _Optional[str] = ..., image: _Optional[bytes] = ..., width: _Optional[int] = ..., height: _Optional[int] = ..., unix_time: _Optional[float] = ...) -> None: ...

class SentenceSample(_message.Message):
    __slots__ = ("sentence", "semantic_reward", "physical_reward")
    SENTENCE_FIELD_NUMBER: _ClassVar[int]
    SEMANTIC_REWARD_FIELD_NUMBER: _ClassVar[int]
    PHYSICAL_REWARD_FIELD_NUMBER: _ClassVar[int]
    sentence: str
    semantic_reward: float
    physical_reward: float
    def __init__(self, sentence: _Optional[str] = ..., semantic_reward: _Optional[float] = ..., physical_reward: _Optional[float] = ...) -> None: ...

class TrainerProgress(_message.Message):
    __slots__ = ("run", "task", "reward", "steps", "total_steps", "steps_per_second", "physical_return", "semantic_reward", "explained_variance", "cache_hit_rate", "samples", "unix_time")
    RUN_FIELD_NUMBER: _ClassVar[int]
    TASK_FIELD_NUMBER: _ClassVar[int]
    REWARD_FIELD_NUMBER: _ClassVar[int]
    STEPS_FIELD_NUMBER: _ClassVar[int]
    TOTAL_STEPS_FIELD_NUMBER: _ClassVar[int]
    STEPS_PER_SECOND_FIELD_NUMBER: _ClassVar[int]
    PHYSICAL_RETURN_FIELD_NUMBER: _ClassVar[int]
    SEMANTIC_REWARD_FIELD_NUMBER: _ClassVar[int]
    EXPLAINED_VARIANCE_FIELD_NUMBER: _ClassVar[int]
    CACHE_HIT_RATE_FIELD_NUMBER: _ClassVar[int]
    SAMPLES_FIELD_NUMBER: _ClassVar[int]
    UNIX_TIME_FIELD_NUMBER: _ClassVar[int]
    run: str
    task: str
    reward: str
    steps: int
    total_steps: int
    steps_per_second: float
    physical_return: float
    semantic_reward: float
    explained_variance: float
    cache_hit_rate: float
    samples: _containers.RepeatedCompositeFieldContainer[SentenceSample]
    unix_time: float
    def __init__(self, run: _Optional[str] = ..., task: _Optional[str] = ..., reward: _Optional[str] = ..., steps: _Optional[int] = ..., total_steps: _Optional[int] = ..., steps_per_second: _Optional[float] = ..., physical_return: _Optional[float] = ..., semantic_reward: _Optional[float] = ..., explained_variance: _Optional[float] = ..., cache_hit_rate: _Optional[float] = ..., samples: _Optional[_Iterable[_Union[SentenceSample, _Mapping]]] = ..., unix_time: _Optional[float] = ...) -> None: ...
