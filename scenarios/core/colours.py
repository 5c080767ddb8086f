"""The colours of channels in figures and videos."""

from __future__ import annotations

#: The colour of "no action took effect".
from selection.channel_table import ChannelTable
from selection.channels import DEFAULT_CHANNELS

#: The colour of "no action took effect".
NONE_COLOUR = "#d9d9d9"
#: Colours of channels no table names (a recording made with another table), by a stable hash of the name.
FALLBACK_COLOURS = ("#e7298a", "#66a61e", "#e6ab02", "#a6761d", "#1b9e77", "#d95f02", "#7570b3", "#666666")


def channel_colour(name: str, channels: ChannelTable = DEFAULT_CHANNELS) -> str:
    """The figure colour of channel (or effect) ``name``: the table's, grey for "none", and for a
    name the table does not hold one of `FALLBACK_COLOURS`, the same for the same name; never a KeyError."""
    if name in channels.names:
        return channels.colour(name)
    if name == "none":
        return NONE_COLOUR
    return FALLBACK_COLOURS[sum(map(ord, name)) % len(FALLBACK_COLOURS)]
