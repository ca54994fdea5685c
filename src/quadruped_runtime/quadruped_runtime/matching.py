"""Whether named nodes will get what this node publishes (rclpy's graph API; used by the simulator and the leg
controllers' ``wait_for_subscribers``).

A reliable writer sends only to the readers it has discovered, and discovery runs separately at each end of a
topic: a recorder's subscription that the graph shows is not yet one the writer sends to. A launch's recorder
holds the whole trial only if every writer whose messages it records has matched it before the first message.
"""
from __future__ import annotations


def absent(node, names, publishers) -> list[str]:
    """The nodes among ``names`` (full names, e.g. ``/recorder``; '' ignored) that do not yet subscribe to every
    topic of ``publishers``, or whose subscription there these writers have not matched yet."""
    missing = []
    for name in (n for n in names if n):
        for pub in publishers:
            subs = node.get_subscriptions_info_by_topic(pub.topic_name)
            if not any(f"{i.node_namespace.rstrip('/')}/{i.node_name}" == name for i in subs) \
                    or pub.get_subscription_count() < len(subs):
                missing.append(name)
                break
    return missing
