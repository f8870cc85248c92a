"""What the tests can check of a macOS binary without a Mac: a reader of the
Mach-O format (Apple's <mach-o/loader.h>, <mach-o/fat.h>, and the code
signature's CodeDirectory of <kern/cs_blobs.h>), enough for the header, the
load commands, the exported symbols and the ad-hoc signature's page hashes."""

import hashlib
import struct
from dataclasses import dataclass, field

MH_MAGIC_64 = 0xFEEDFACF
FAT_MAGIC = 0xCAFEBABE
MH_DYLIB = 6
CPU_TYPES = {0x01000007: "x86_64", 0x0100000C: "arm64"}

LC_SYMTAB = 0x2
LC_LOAD_DYLIB = 0xC
LC_ID_DYLIB = 0xD
LC_LOAD_WEAK_DYLIB = 0x80000018
LC_REEXPORT_DYLIB = 0x8000001F
LC_CODE_SIGNATURE = 0x1D
LC_BUILD_VERSION = 0x32
LC_DYLD_INFO_ONLY = 0x80000022
LC_DYLD_EXPORTS_TRIE = 0x80000033
LC_VERSION_MIN_MACOSX = 0x24

N_EXT = 0x01
N_TYPE = 0x0E
N_SECT = 0x0E

CSMAGIC_EMBEDDED_SIGNATURE = 0xFADE0CC0
CSMAGIC_CODEDIRECTORY = 0xFADE0C02
CS_HASHTYPE_SHA256 = 2


@dataclass
class MachO:
    """One architecture's dynamic library."""
    architecture: str
    filetype: int
    install_name: str = ""
    dylibs: list = field(default_factory=list)      # the libraries it loads
    minimum_macos: str = ""
    exported: set = field(default_factory=set)      # the export trie's symbols, without the leading _
    external: set = field(default_factory=set)      # the symbol table's defined external symbols
    signature: tuple = None                          # (offset, size) of the code signature


def _version(packed):
    return f"{packed >> 16}.{(packed >> 8) & 0xFF}"


def _c_string(data, offset):
    return data[offset:data.index(b"\0", offset)].decode()


def _uleb(data, offset):
    value = shift = 0
    while True:
        byte = data[offset]
        offset += 1
        value |= (byte & 0x7F) << shift
        shift += 7
        if byte < 0x80:
            return value, offset


def _trie(trie):
    """The symbols of a dyld export trie, without the leading _."""
    symbols, pending = set(), [(0, b"")]
    while pending and trie:
        node, prefix = pending.pop()
        info_size, offset = _uleb(trie, node)
        if info_size:
            symbols.add(prefix.decode().removeprefix("_"))
        offset += info_size
        children = trie[offset]
        offset += 1
        for _ in range(children):
            end = trie.index(b"\0", offset)
            label = trie[offset:end]
            child, offset = _uleb(trie, end + 1)
            pending.append((child, prefix + label))
    return symbols


def parse(data):
    """A thin (single-architecture) 64-bit little-endian Mach-O."""
    magic, cputype, _, filetype, ncmds, _, _, _ = struct.unpack_from("<IiiIIIII", data, 0)
    if magic != MH_MAGIC_64:
        raise ValueError(f"not a 64-bit Mach-O (magic {magic:#x})")
    binary = MachO(CPU_TYPES.get(cputype & 0xFFFFFFFF, hex(cputype)), filetype)
    offset = 32
    for _ in range(ncmds):
        cmd, size = struct.unpack_from("<II", data, offset)
        if cmd in (LC_ID_DYLIB, LC_LOAD_DYLIB, LC_LOAD_WEAK_DYLIB, LC_REEXPORT_DYLIB):
            (name_offset,) = struct.unpack_from("<I", data, offset + 8)
            name = _c_string(data, offset + name_offset)
            if cmd == LC_ID_DYLIB:
                binary.install_name = name
            else:
                binary.dylibs.append(name)
        elif cmd == LC_BUILD_VERSION:
            _, minos = struct.unpack_from("<II", data, offset + 8)
            binary.minimum_macos = _version(minos)
        elif cmd == LC_VERSION_MIN_MACOSX:
            (minos,) = struct.unpack_from("<I", data, offset + 8)
            binary.minimum_macos = _version(minos)
        elif cmd == LC_SYMTAB:
            symoff, nsyms, stroff, _ = struct.unpack_from("<IIII", data, offset + 8)
            for k in range(nsyms):
                strx, n_type, _, _, _ = struct.unpack_from("<IBBhQ", data, symoff + 16 * k)
                if n_type & N_EXT and n_type & N_TYPE == N_SECT:
                    binary.external.add(_c_string(data, stroff + strx).removeprefix("_"))
        elif cmd == LC_DYLD_INFO_ONLY:
            export_off, export_size = struct.unpack_from("<II", data, offset + 40)
            binary.exported = _trie(data[export_off:export_off + export_size])
        elif cmd == LC_DYLD_EXPORTS_TRIE:
            export_off, export_size = struct.unpack_from("<II", data, offset + 8)
            binary.exported = _trie(data[export_off:export_off + export_size])
        elif cmd == LC_CODE_SIGNATURE:
            binary.signature = struct.unpack_from("<II", data, offset + 8)
        offset += size
    return binary


def signature_problems(data, binary):
    """What is wrong with the ad-hoc code signature of `binary` (arm64 macOS
    loads nothing unsigned): [] if its CodeDirectory's SHA-256 page hashes
    match the file's pages up to the signature."""
    if binary.signature is None:
        return ["no LC_CODE_SIGNATURE"]
    start, _ = binary.signature
    magic, _, count = struct.unpack_from(">III", data, start)
    if magic != CSMAGIC_EMBEDDED_SIGNATURE:
        return [f"signature magic {magic:#x}"]
    for k in range(count):
        _, blob = struct.unpack_from(">II", data, start + 12 + 8 * k)
        cd = start + blob
        if struct.unpack_from(">I", data, cd)[0] != CSMAGIC_CODEDIRECTORY:
            continue
        (_, _, _, _, hash_offset, _, _, code_slots, code_limit, hash_size, hash_type, _,
         page_shift) = struct.unpack_from(">IIIIIIIIIBBBB", data, cd)
        if hash_type != CS_HASHTYPE_SHA256:
            return [f"hash type {hash_type}"]
        page = 1 << page_shift
        problems = []
        for slot in range(code_slots):
            chunk = data[slot * page:min((slot + 1) * page, code_limit)]
            expected = data[cd + hash_offset + slot * hash_size:cd + hash_offset + (slot + 1) * hash_size]
            if hashlib.sha256(chunk).digest()[:hash_size] != expected:
                problems.append(f"page {slot} does not match its hash")
        if code_limit != start:
            problems.append(f"the signature covers {code_limit} bytes, the code is {start}")
        return problems
    return ["no CodeDirectory"]
