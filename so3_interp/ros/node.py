"""
The so3_interp ROS 2 node: its parameters and profiles, its channels, and how it spins.

Only an adapter: the planner (:mod:`so3_interp.planner`) does validation, the choice, the
samples, their timing and rates; :mod:`so3_interp.ros.params` and
:mod:`so3_interp.ros.profiles` hold the parameter rules, :mod:`so3_interp.ros.channel` the
service, waypoint input and topics of the node and of each profile.  :func:`main` spins the
node on a :class:`~so3_interp.ros.executor.HandoffExecutor`: quick callbacks on its own thread,
large plans on a thread for each channel, so that no request waits behind another channel's
large plan, nor do the parameter services.
"""

from functools import partial
import sys
import threading
from typing import Any, Dict, List, Optional, Set

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)
import rclpy
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.executors import Executor, ExternalShutdownException
from rclpy.logging import get_logger
from rclpy.node import Node
from rclpy.parameter import Parameter

from .channel import Channel
from .executor import HandoffExecutor
from .params import canonical, constraints, PARAMETERS, ParameterSpec, validate
from .profiles import check_profiles, CONSTRAINTS, DESCRIPTION, PROFILES, qualified, \
    RUNTIME_REFUSAL

#: The longest wait of the executor in :func:`spin` (s).
SPIN_TIMEOUT = 0.25
#: After Ctrl-C or SIGTERM, the longest wait for a large request to abandon its work (s).
FINISH_TIMEOUT = 1.0
#: How often Python hands the GIL from a thread that holds it to one that waits (s); 5 ms by
#: default.  A small request, the parameter services and the stream each need it for a moment
#: while another channel fills 100,000 messages.
SWITCH_INTERVAL = 0.0005


def descriptor(spec: ParameterSpec) -> ParameterDescriptor:
    """Describe one parameter for ROS: description, allowed values or range."""
    result = ParameterDescriptor(description=spec.description,
                                 additional_constraints=constraints(spec),
                                 dynamic_typing=spec.dynamic_typing)
    if isinstance(spec.default, int):
        result.integer_range = [IntegerRange(from_value=spec.low, to_value=spec.high, step=1)]
    elif isinstance(spec.default, float):
        result.floating_point_range = [
            FloatingPointRange(from_value=spec.low, to_value=spec.high, step=0.0)]
    return result


class Interpolator(Node):
    """The node ``so3_interp``; keyword arguments go to :class:`rclpy.node.Node`."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__('so3_interp', **kwargs)
        # Written by the parameter callbacks, read by every channel's requests.
        self._lock = threading.Lock()
        self._values: Dict[str, Any] = {}
        self._bases: Dict[str, str] = {}  # a declared parameter of ours -> its PARAMETERS name
        self._profiles: List[str] = []
        self._explicit: Set[str] = set()  # profile parameters with a value of their own
        self._following = False  # set while profiles' unset parameters follow the node's
        self._declaring = True
        # Added before declaring, so overrides from -p or a params file are checked too.
        self.add_pre_set_parameters_callback(self._canonical_parameters)
        self.add_on_set_parameters_callback(self._check_parameters)
        self.add_post_set_parameters_callback(self._store_parameters)
        for spec in PARAMETERS:
            self._declare('', spec)
        self._profiles = self._declare_profiles()
        for profile in self._profiles:
            for spec in PARAMETERS:
                self._declare(profile, spec)
        self._declaring = False
        self._channels = [Channel(self, profile, partial(self._snapshot, profile))
                          for profile in [''] + self._profiles]
        self._groups = {channel.group: channel for channel in self._channels}
        logger = self.get_logger()
        logger.info(f'serving {self._channels[0].service.service_name}')
        for profile, channel in zip(self._profiles, self._channels[1:]):
            logger.info(f'profile {profile}: serving {channel.service.service_name}')

    @property
    def channels(self) -> int:
        """How many channels the node serves: its own and one per profile."""
        return len(self._channels)

    def slow(self, entity: Any) -> bool:
        """Whether ``entity``'s callback may take long (a channel's large plan): hand it off."""
        channel = self._groups.get(entity.callback_group)
        return channel is not None and channel.slow(entity)

    def _declare(self, profile: str, spec: ParameterSpec) -> None:
        """Declare ``spec`` for ``profile`` ('' the node's own); unset, a profile's follows."""
        name = qualified(profile, spec.name)
        self._bases[name] = spec.name
        if not profile:
            value = self.declare_parameter(name, spec.default, descriptor(spec)).value
        elif spec.dynamic_typing:
            value = self.declare_parameter(name, None, descriptor(spec)).value
        else:
            value = self.declare_parameter(
                name, Parameter.Type.from_parameter_value(spec.default), descriptor(spec)).value
        if value is None:
            self._follow(spec.name, [name])
        elif canonical(spec.name, value) is not value:  # e.g. -p stream:=off, a bool
            self.set_parameters([Parameter(name, value=value)])

    def _declare_profiles(self) -> List[str]:
        """Declare ``profiles`` (checked by :func:`check_profiles`) and return its names."""
        parameter = self.declare_parameter(PROFILES, Parameter.Type.STRING_ARRAY,
                                           ParameterDescriptor(description=DESCRIPTION,
                                                               additional_constraints=CONSTRAINTS))
        if parameter.value is None:
            self.set_parameters([Parameter(PROFILES, Parameter.Type.STRING_ARRAY, [])])
        return list(self.get_parameter(PROFILES).value)

    def _follow(self, base: str, names: List[str]) -> None:
        """Set profile parameters ``names`` to the node's value of ``base``, as unset ones."""
        self._following = True
        try:
            results = self.set_parameters([Parameter(name, value=self._values[base])
                                           for name in names])
        finally:
            self._following = False
        for name, result in zip(names, results):
            if not result.successful:  # the node's value passed the same rules
                raise RuntimeError(f'{name} cannot follow {base}: {result.reason}')

    def _snapshot(self, profile: str) -> Dict[str, Any]:
        """Return the parameters of ``profile`` ('' the node's own), all of one moment."""
        with self._lock:
            return {spec.name: self._values[qualified(profile, spec.name)]
                    for spec in PARAMETERS}

    def _canonical_parameters(self, parameters: List[Parameter]) -> List[Parameter]:
        result = []
        for parameter in parameters:
            base = self._bases.get(parameter.name, parameter.name)
            value = canonical(base, parameter.value)
            result.append(parameter if value is parameter.value
                          else Parameter(parameter.name, value=value))
        return result

    def _check_parameters(self, parameters: List[Parameter]) -> SetParametersResult:
        for parameter in parameters:
            reason = self._refusal(parameter)
            if reason is not None:
                return SetParametersResult(successful=False, reason=reason)
        return SetParametersResult(successful=True)

    def _refusal(self, parameter: Parameter) -> Optional[str]:
        """Return why ``parameter`` cannot be set now, or None if it can."""
        name = parameter.name
        if parameter.type_ is Parameter.Type.NOT_SET:
            # Declared without a value (a profile's, to follow the node's): never later.
            return None if self._declaring else f'{name} cannot be unset'
        if name == PROFILES:
            if self._profiles or not self._declaring:
                return RUNTIME_REFUSAL
            return check_profiles(list(parameter.value))
        if name in self._bases:
            return validate(self._bases[name], parameter.value)
        return None  # not ours: use_sim_time, ...

    def _store_parameters(self, parameters: List[Parameter]) -> None:
        changed = []
        with self._lock:
            for parameter in parameters:
                name = parameter.name
                if name not in self._bases or parameter.type_ is Parameter.Type.NOT_SET:
                    continue
                base = self._bases[name]
                self._values[name] = canonical(base, parameter.value)
                if name != base and not self._following:
                    self._explicit.add(name)
                elif name == base:
                    changed.append(base)
        for base in changed:
            followers = [qualified(profile, base) for profile in self._profiles
                         if qualified(profile, base) not in self._explicit
                         and qualified(profile, base) in self._values]
            if followers:
                self._follow(base, followers)

    def destroy_node(self) -> None:
        """Stop the streams, then destroy the node."""
        for channel in self._channels:
            channel.destroy()
        super().destroy_node()


def spin(executor: Executor) -> None:
    """
    Spin ``executor`` until its context is shut down (Ctrl-C, SIGTERM).

    Unlike ``rclpy.spin``, never waits for longer than SPIN_TIMEOUT: rclpy's signal handler
    wakes the executor before it shuts the context down, so a wait begun in between would
    never end (a SIGTERM then hangs the node); the timeout bounds that to SPIN_TIMEOUT.
    """
    try:
        while executor.context.ok():
            executor.spin_once(timeout_sec=SPIN_TIMEOUT)
    except Exception:
        # Also racing the shutdown: rclpy cannot make a wait set with a context shut down,
        # and a callback cut short by it (its response can no longer be sent) raises here.
        if executor.context.ok():
            raise


def main(args: Optional[List[str]] = None) -> int:
    """Run the node until Ctrl-C or SIGTERM; 1 if a parameter override is invalid."""
    rclpy.init(args=args)
    sys.setswitchinterval(SWITCH_INTERVAL)
    node = executor = None
    try:
        node = Interpolator()
        # A pool thread for each channel, whose callbacks exclude one another.
        executor = HandoffExecutor(node.channels, node.slow)
        executor.add_node(node)
        spin(executor)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (InvalidParameterTypeException, InvalidParameterValueException) as error:
        get_logger('so3_interp').fatal(str(error))
        return 1
    finally:
        if executor is not None:
            # A large request abandons its work at its next step once the context is down.
            executor.finish(FINISH_TIMEOUT)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
