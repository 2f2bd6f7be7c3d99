#!/usr/bin/env python3
"""Writes the malformed inbound DDS sample corpus (*.hex): raw CDR payloads (little-endian,
with the 4-byte encapsulation header) for the bridge's inbound topics, each with the topic
and a word the rejection reason must contain. Run from this folder; the .hex files are
committed, this script documents how they were made."""
import math
import struct


class Cdr:
    def __init__(self):
        self.b = bytearray()

    def align(self, n):
        while len(self.b) % n:
            self.b.append(0)

    def u8(self, v):
        self.b += struct.pack('<B', v)
        return self

    def u32(self, v):
        self.align(4)
        self.b += struct.pack('<I', v)
        return self

    def i32(self, v):
        self.align(4)
        self.b += struct.pack('<i', v)
        return self

    def i64(self, v):
        self.align(8)
        self.b += struct.pack('<q', v)
        return self

    def u64(self, v):
        self.align(8)
        self.b += struct.pack('<Q', v)
        return self

    def f64(self, v):
        self.align(8)
        self.b += struct.pack('<d', v)
        return self

    def s(self, text, length=None):
        data = text.encode() + b'\0'
        self.u32(len(data) if length is None else length)
        self.b += data
        return self


def header(c, sec=1, nanosec=0, frame='map'):
    return c.i32(sec).u32(nanosec).s(frame)


def mission(mission_id='m1', kind=0, goals=((10.0, 0.0, 0.0, 0, 0),), nanosec=0, count=None,
            source='test', sequence=1, tail=True):
    c = header(Cdr(), nanosec=nanosec)
    c.s(mission_id).u8(kind).u32(len(goals) if count is None else count)
    for x, y, heading, has_heading, lanelet in goals:
        c.f64(x).f64(y).f64(heading).u8(has_heading).i64(lanelet)
    return bytes(c.s(source).u64(sequence).b if tail else c.b)


def operator(command=0, source='test', reason='', nanosec=0, sequence=1):
    c = header(Cdr(), nanosec=nanosec, frame='')
    return bytes(c.u8(command).s(source).s(reason).u64(sequence).b)


ENC = bytes([0, 1, 0, 0])  # CDR little-endian
MR, OC = 'mission/request', 'operator/command'
corpus = {
    'encapsulation_only': (MR, 'CDR', ENC),
    'truncated_header': (MR, 'CDR', ENC + mission()[:6]),
    'truncated_goal': (MR, 'CDR', ENC + mission(tail=False)[:-5]),
    'huge_string_length': (MR, 'CDR', ENC + bytes(header(Cdr()).u32(0xFFFFFFF0).b) + b'abc'),
    'goal_count_beyond_payload': (MR, 'goals claims', ENC + mission(count=0x7FFFFFFF)),
    'unknown_encapsulation': (MR, 'CDR', bytes([0x7f, 0x7f, 0, 0]) + mission()),
    'nan_goal': (MR, 'not finite', ENC + mission(goals=((math.nan, 1.0, 0.0, 0, 0),))),
    'infinite_heading': (MR, 'heading', ENC + mission(goals=((1.0, 1.0, math.inf, 1, 0),))),
    'far_away_goal': (MR, 'farther', ENC + mission(goals=((1e12, 0.0, 0.0, 0, 0),))),
    'negative_lanelet': (MR, 'lanelet_id', ENC + mission(goals=((1.0, 1.0, 0.0, 0, -5),))),
    'unknown_kind': (MR, 'kind', ENC + mission(kind=9)),
    'empty_mission_id': (MR, 'mission_id', ENC + mission(mission_id='')),
    'control_character_id': (MR, 'control character', ENC + mission(mission_id='a\x01b')),
    'new_without_goals': (MR, 'goals is empty', ENC + mission(goals=())),
    'too_many_goals': (MR, 'at most', ENC + mission(goals=tuple((float(i), 0.0, 0.0, 0, 0) for i in range(65)))),
    'bad_nanosec': (MR, 'nanosec', ENC + mission(nanosec=1_500_000_000)),
    'operator_unknown_command': (OC, 'command', ENC + operator(command=7)),
    'operator_truncated': (OC, 'CDR', ENC + operator()[:9]),
    'operator_long_reason': (OC, 'longer', ENC + operator(reason='x' * 300)),
    'operator_control_character_source': (OC, 'source contains', ENC + operator(source='op\x1b[2J')),
    'mission_source_too_long': (MR, 'source is longer', ENC + mission(source='s' * 300)),
}

for name, (topic, expect, payload) in corpus.items():
    with open(name + '.hex', 'w') as f:
        f.write(f'# topic: {topic}\n# expect: {expect}\n')
        for i in range(0, len(payload), 32):
            f.write(payload[i:i + 32].hex(' ') + '\n')
